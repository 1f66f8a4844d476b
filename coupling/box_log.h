// A DEM box's messages in the dem stage: its own log file, the terminal
// shown only the progress of a long box.
#pragma once

#include <chrono>
#include <fstream>
#include <streambuf>
#include <string>

namespace cocoa::coupling
{
  /// While it lives, everything written to std::cout goes to the file
  /// @p path; lines of progress (they hold " wall ") printed more than a
  /// few seconds after it was made are also shown on the terminal, after
  /// @p prefix.
  class BoxLog : public std::streambuf
  {
  public:
    BoxLog(const std::string &path, std::string prefix);
    ~BoxLog() override;

  protected:
    int
    overflow(int c) override;
    int
    sync() override;

  private:
    void
                                          emit();
    std::ofstream                         file;
    std::streambuf                       *terminal;
    std::string                           prefix, line;
    std::chrono::steady_clock::time_point start;
  };
} // namespace cocoa::coupling
