// Checked output files. Every output of a run goes through these, so a write that fails (disk
// full, I/O error, a folder that vanished) ends the run with an error naming the file instead of
// a silently truncated result.
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>

#include "neckdyn/errors.hpp"

namespace neckdyn {

// A file written in blocks (rows of a table, state blocks of an LS-DYNA ASCII file). commit()
// flushes and checks the block; when a write of the block failed, the file is cut back to the
// end of the last committed block, so it only ever holds whole blocks, and OutputError names the
// file and the system's reason.
class OutputFile {
 public:
  OutputFile() = default;
  explicit OutputFile(const std::string& path) { open(path); }
  void open(const std::string& path);  // creates or truncates; throws OutputError
  ~OutputFile();                                 // closes without checking: call close()
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  bool is_open() const { return f_ != nullptr; }
  const std::string& path() const { return path_; }
  std::FILE* stream() { return f_; }  // for fprintf; the block is checked at commit()
  void write(std::string_view text);
  void commit();  // flush and check the block written since the last commit
  void close();   // commit and close, checked

 private:
  [[noreturn]] void fail(int err);
  std::FILE* f_ = nullptr;
  std::string path_;
  long committed_ = 0;  // file size after the last good commit
  int err_ = 0;         // errno of the first failed write of the block
};

// Writes `content` to `path` atomically: to path.tmp, checked, then renamed over path, so a
// reader sees the old file or the new one, never a part. Throws OutputError (the temporary file
// is removed).
void write_file_atomically(const std::string& path, std::string_view content);

// Renames `from` over `to`; throws OutputError naming both.
void rename_output(const std::string& from, const std::string& to);

}  // namespace neckdyn
