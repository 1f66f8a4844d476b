// Integrity of the files exchanged between stages: a stage records the
// SHA-256 of each of its output files in its manifest (<stage>.run.json,
// "checksums") when it finishes; every reader of an exchange file checks it
// against that record, so that a file damaged or edited after its stage
// wrote it stops the reading stage with a message naming it.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace cocoa
{
  /// The checksum recorded for a file: "sha256:" and 64 hex digits.
  std::string
  file_checksum(const std::string &path);

  /// The (name, checksum) pairs of a manifest's "checksums" object; empty if
  /// the manifest records none (a stage still running, or an older cocoa).
  std::vector<std::pair<std::string, std::string>>
  recorded_checksums(const std::string &manifest);

  /// Check @p path against the checksums recorded by the complete stages
  /// whose manifests lie in its folder. A file they list passes if one of
  /// them records its present checksum; otherwise an InputError names the
  /// file, the stage and the manifest. A file no complete manifest lists (a
  /// file from elsewhere, or of a stage still running) is not checked.
  void
  verify_file(const std::string &path);
} // namespace cocoa
