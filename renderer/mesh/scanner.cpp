#include "mesh/scanner.h"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <sstream>

#include "util/error.h"

namespace vkvr {
namespace {
bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }
}  // namespace

std::string printable(std::string_view token) {
  std::string out = "'";
  for (char c : token.substr(0, 40)) out += (c >= 32 && c < 127) ? c : '?';
  return out + (token.size() > 40 ? "...'" : "'");
}

std::string shortNumber(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

bool equalsIgnoreCase(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}

Scanner::Scanner(const std::filesystem::path& file) : name_(file.string()) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(name_, "", "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(name_, "", "read error");
  data_ = std::move(ss).str();
}

Scanner::Scanner(std::string name, std::string contents) : name_(std::move(name)), data_(std::move(contents)) {}

void Scanner::skipSpace() {
  while (pos_ < data_.size() && isSpace(data_[pos_])) ++pos_;
}

bool Scanner::atEnd() {
  skipSpace();
  return pos_ >= data_.size();
}

std::string_view Scanner::token(std::string_view what) {
  skipSpace();
  if (pos_ >= data_.size()) fail(pos_, "unexpected end of file; expected " + std::string(what));
  const size_t start = pos_;
  while (pos_ < data_.size() && !isSpace(data_[pos_])) ++pos_;
  return std::string_view(data_).substr(start, pos_ - start);
}

std::string_view Scanner::peekToken() {
  const size_t saved = pos_;
  skipSpace();
  size_t end = pos_;
  while (end < data_.size() && !isSpace(data_[end])) ++end;
  std::string_view t = std::string_view(data_).substr(pos_, end - pos_);
  pos_ = saved;
  return t;
}

std::string_view Scanner::restOfLine() {
  const size_t start = pos_;
  while (pos_ < data_.size() && data_[pos_] != '\n') ++pos_;
  size_t end = pos_;
  if (pos_ < data_.size()) ++pos_;
  if (end > start && data_[end - 1] == '\r') --end;
  return std::string_view(data_).substr(start, end - start);
}

std::vector<std::string_view> Scanner::lineTokens() {
  std::vector<std::string_view> out;
  const std::string_view line = restOfLine();
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && isSpace(line[i])) ++i;
    const size_t s = i;
    while (i < line.size() && !isSpace(line[i])) ++i;
    if (i > s) out.push_back(line.substr(s, i - s));
  }
  return out;
}

void Scanner::skipLine() { restOfLine(); }

void Scanner::skipCommentLines(char c) {
  for (;;) {
    size_t p = pos_;
    while (p < data_.size() && (data_[p] == ' ' || data_[p] == '\t' || data_[p] == '\r' || data_[p] == '\n')) ++p;
    if (p >= data_.size() || data_[p] != c) return;
    pos_ = p;
    skipLine();
  }
}

double Scanner::number(std::string_view what) {
  const std::string_view t = token(what);
  return numberIn(t, pos_ - t.size(), what);
}

int64_t Scanner::integer(std::string_view what) {
  const std::string_view t = token(what);
  return integerIn(t, pos_ - t.size(), what);
}

double Scanner::numberIn(std::string_view t, size_t at, std::string_view what) const {
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  double v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || end != t.data() + t.size())
    fail(at, "expected " + std::string(what) + " (a number), found " + printable(t));
  return v;
}

int64_t Scanner::integerIn(std::string_view t, size_t at, std::string_view what) const {
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  int64_t v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || end != t.data() + t.size())
    fail(at, "expected " + std::string(what) + " (an integer), found " + printable(t));
  return v;
}

const char* Scanner::bytes(size_t n, std::string_view what) {
  if (n > remaining())
    failAtByte(pos_, "short binary block: " + std::string(what) + " needs " + std::to_string(n) + " bytes, " +
                         std::to_string(remaining()) + " left");
  const char* p = data_.data() + pos_;
  pos_ += n;
  return p;
}

int64_t Scanner::lineOf(size_t offset) const {
  offset = std::min(offset, data_.size());
  return 1 + std::count(data_.begin(), data_.begin() + std::ptrdiff_t(offset), '\n');
}

std::string Scanner::place(size_t offset) const {
  return byteOffsets_ ? "byte " + std::to_string(offset) : "line " + std::to_string(lineOf(offset));
}

void Scanner::fail(size_t offset, const std::string& what) const { throw InputError(name_, place(offset), what); }

void Scanner::failAtLine(size_t offset, const std::string& what) const {
  throw InputError(name_, "line " + std::to_string(lineOf(offset)), what);
}

void Scanner::failAtByte(size_t offset, const std::string& what) const {
  throw InputError(name_, "byte " + std::to_string(offset), what);
}

}  // namespace vkvr
