#include "coupling/box_log.h"

#include <iostream>

namespace cocoa::coupling
{
  BoxLog::BoxLog(const std::string &path, std::string prefix)
    : file(path)
    , terminal(std::cout.rdbuf())
    , prefix(std::move(prefix))
    , start(std::chrono::steady_clock::now())
  {
    std::cout.rdbuf(this);
  }

  BoxLog::~BoxLog()
  {
    if (!line.empty())
      emit();
    std::cout.rdbuf(terminal);
  }

  int
  BoxLog::overflow(int c)
  {
    if (c == traits_type::eof())
      return 0;
    line += char(c);
    if (c == '\n')
      emit();
    return c;
  }

  int
  BoxLog::sync()
  {
    file.flush();
    return terminal->pubsync();
  }

  void
  BoxLog::emit()
  {
    file << line << std::flush;
    const double t =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (t > 5 && line.find(" wall ") != std::string::npos)
      {
        const std::string out = prefix + line;
        terminal->sputn(out.data(), out.size());
        terminal->pubsync();
      }
    line.clear();
  }
} // namespace cocoa::coupling
