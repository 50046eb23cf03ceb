// Output files are written to a temporary sibling and renamed into place, so a crash or an
// error never leaves a half-written file behind.
#pragma once

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>

namespace pointing {

/// Writes `content` to `path` atomically (temporary file in the same folder, then rename).
/// @throws FileError if the folder is not writable or the write fails.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& content);

/// Calls `write` with a stream onto a temporary file, then renames it to `path`.
/// If `write` throws, the temporary is removed and `path` is untouched.
void WriteFileAtomically(const std::filesystem::path& path,
                         const std::function<void(std::ostream&)>& write);

/// Checks up front that WriteFileAtomically(path, ...) can write there: creates and removes the
/// temporary sibling it would use. For outputs written at the end of a long run (pointing-robot
/// --tracks), so a bad path fails before the run, not after it.
/// @throws FileError if the folder is missing or not writable, or `path` is a folder.
void CheckWritable(const std::filesystem::path& path);

/// Creates output folder `dir` and its parents (nothing to do if it exists).
/// @throws FileError "cannot create the <what> folder: <reason>" (e.g. a file in the way).
void CreateOutputFolder(const std::filesystem::path& dir, const std::string& what);

/// Reads a whole file, the one reader of the text formats (YAML, CSV), so all of them refuse a bad
/// path alike. @throws FileError "file not found", "cannot read the file: it is a folder" or
/// "cannot read the file: <reason>" (e.g. no permission).
std::string ReadTextFile(const std::filesystem::path& path);

}  // namespace pointing
