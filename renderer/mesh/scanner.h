// A whole mesh file in memory, read as whitespace-separated tokens and raw
// binary blocks, with error messages that name the file and the line (text)
// or byte offset (binary) where the problem is. Shared by the text and
// legacy-VTK readers; every read is bounds-checked, so garbage input ends in
// an InputError, never a crash or a hang.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace vkvr {

class Scanner {
 public:
  explicit Scanner(const std::filesystem::path& file);  // reads it all; InputError if unreadable
  Scanner(std::string name, std::string contents);      // for in-memory data

  const std::string& name() const { return name_; }
  size_t pos() const { return pos_; }
  size_t size() const { return data_.size(); }
  size_t remaining() const { return data_.size() - pos_; }

  // Skips whitespace; true when nothing but whitespace is left.
  bool atEnd();
  // The next token, or an InputError "expected <what>" at end of file.
  std::string_view token(std::string_view what);
  // The next token without consuming it ("" at end of file).
  std::string_view peekToken();
  // The tokens left on the current line (consumes the line break).
  std::vector<std::string_view> lineTokens();
  // The rest of the current line, verbatim (consumes the line break).
  std::string_view restOfLine();
  // Skips what is left of the current line, line break included: binary data
  // starts right after the line that announces it.
  void skipLine();
  // Skips whole lines that start with c (after leading blanks).
  void skipCommentLines(char c);

  double number(std::string_view what);    // a decimal floating-point token (nan/inf allowed)
  int64_t integer(std::string_view what);  // a decimal integer token
  // The same for a token already taken (lineTokens()) that starts at offset.
  double numberIn(std::string_view token, size_t offset, std::string_view what) const;
  int64_t integerIn(std::string_view token, size_t offset, std::string_view what) const;

  // n raw bytes, or an InputError "short binary block" naming the byte offset.
  const char* bytes(size_t n, std::string_view what);

  // 1-based line number of a byte offset (counted on demand, for messages).
  int64_t lineOf(size_t offset) const;
  bool atLineStart() const { return pos_ == 0 || data_[pos_ - 1] == '\n'; }
  // After this, every error names a byte offset (line numbers mean nothing
  // once binary blocks are mixed in).
  void useByteOffsets() { byteOffsets_ = true; }
  // Where offset is, for a message: "line N", or "byte N" after useByteOffsets().
  std::string place(size_t offset) const;
  // An error at offset, at place(offset).
  [[noreturn]] void fail(size_t offset, const std::string& what) const;
  [[noreturn]] void failAtLine(size_t offset, const std::string& what) const;
  [[noreturn]] void failAtByte(size_t offset, const std::string& what) const;

 private:
  void skipSpace();
  std::string name_, data_;
  size_t pos_ = 0;
  bool byteOffsets_ = false;
};

// A token for an error message: at most 40 characters, non-printable bytes as '?'.
std::string printable(std::string_view token);

// The shortest text that reads back as v (0.5, not 0.500000), for messages.
std::string shortNumber(double v);

// Case-insensitive ASCII comparison (VTK keywords are case-insensitive).
bool equalsIgnoreCase(std::string_view a, std::string_view b);

}  // namespace vkvr
