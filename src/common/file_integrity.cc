#include "common/file_integrity.h"

#include "common/error.h"
#include "common/json.h"
#include "common/sha256.h"

#include <nlohmann/json.hpp>

#include <filesystem>

namespace fs = std::filesystem;

namespace cocoa
{
  namespace
  {
    const std::string manifest_suffix = ".run.json";

    bool
    ends_with(const std::string &s, const std::string &tail)
    {
      return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
    }

    struct Manifest
    {
      std::string                                      stage, status, written;
      std::vector<std::pair<std::string, std::string>> checksums;
    };

    std::string
    string_member(const nlohmann::ordered_json &j, const std::string &key)
    {
      const auto it = j.find(key);
      return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
    }

    Manifest
    read_manifest(const std::string &path)
    {
      const auto j = read_json(path);
      Manifest   m;
      m.stage      = string_member(j, "stage");
      m.status     = string_member(j, "status");
      m.written    = string_member(j, "written");
      const auto c = j.find("checksums");
      if (c != j.end() && c->is_object())
        for (const auto &[file, sum] : c->items())
          if (sum.is_string())
            m.checksums.emplace_back(file, sum.get<std::string>());
      return m;
    }

    /// What the manifests said of a file so far.
    struct Verdict
    {
      std::string actual; // the file's checksum, once computed
      std::string failed; // the last record it does not match
    };

    /// True if a complete manifest in @p folder records the present checksum
    /// of @p path under @p name; a record that differs goes to @p v.
    bool
    check_in_folder(const fs::path &folder, const std::string &name, const std::string &path,
                    Verdict &v)
    {
      std::error_code ec;
      for (const auto &entry : fs::directory_iterator(folder, ec))
        {
          if (!ends_with(entry.path().filename().string(), manifest_suffix))
            continue;
          Manifest m;
          try
            {
              m = read_manifest(entry.path().string());
            }
          catch (const InputError &)
            {
              continue; // a damaged manifest: its stage is not complete
            }
          if (m.status != "complete")
            continue;
          for (const auto &[file, sum] : m.checksums)
            if (file == name)
              {
                if (v.actual.empty())
                  v.actual = file_checksum(path);
                if (v.actual == sum)
                  return true;
                v.failed = "stage '" + m.stage + "' recorded " + sum + " in " +
                           entry.path().string() + " (" + m.written + ")";
              }
        }
      return false;
    }
  } // namespace

  std::string
  file_checksum(const std::string &path)
  {
    return "sha256:" + sha256_file(path);
  }

  std::vector<std::pair<std::string, std::string>>
  recorded_checksums(const std::string &manifest)
  {
    return read_manifest(manifest).checksums;
  }

  void
  verify_file(const std::string &path)
  {
    const fs::path p(path);
    if (ends_with(p.filename().string(), manifest_suffix) || !fs::is_regular_file(p))
      return; // manifests are read to check the others; a missing file is
              // the reader's to report
    // The manifests of the file's folder list it by its name, those of the
    // folder above by subfolder/name.
    const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
    std::vector<std::pair<fs::path, std::string>> places{{dir, p.filename().string()}};
    if (dir.has_parent_path() && dir.has_filename())
      places.emplace_back(dir.parent_path(), (dir.filename() / p.filename()).string());
    Verdict v;
    for (const auto &[folder, name] : places)
      if (check_in_folder(folder, name, path, v))
        return;
    if (!v.failed.empty())
      throw InputError("'" + path + "' is not the file its stage wrote: its checksum " + v.actual +
                       " differs from the one " + v.failed +
                       ". It was changed or damaged after it was written: restore it, or "
                       "rerun that stage (cocoa FILE.prm --from STAGE).");
  }
} // namespace cocoa
