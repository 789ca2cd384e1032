// Small helpers shared by the harness's writers (report, study, batch summary).
#pragma once

#include <filesystem>
#include <string>

namespace vkvr::harness {

// Writes text atomically (util/atomic_file.h); InputError naming the file otherwise.
void writeText(const std::filesystem::path& file, const std::string& text);

// File-system-safe name: every character but letters and digits becomes '-' (psi:16 -> psi-16).
std::string slug(const std::string& s);

// A CSV field, quoted (quotes doubled) when it holds a comma, quote or line break.
std::string csvField(const std::string& s);

// Text for HTML: < > & " escaped.
std::string htmlEscape(const std::string& s);

}  // namespace vkvr::harness
