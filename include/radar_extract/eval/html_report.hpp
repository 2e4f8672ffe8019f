// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <radar_extract/error.hpp>
#include <radar_extract/eval/detail/svg.hpp>

namespace radar_extract::eval {

/// @brief A static, self-contained HTML page of headings, paragraphs, tables and images
/// (images by relative path, so the page and its pictures move together as one folder).
/// A short inline script writes how many images loaded into `#image-status` and the body's
/// `data-images-loaded` attribute ("k/n"), which is what a headless browser check reads.
class html_report {
 public:
  explicit html_report(std::string title) : title_(std::move(title)) {}

  html_report& heading(const std::string& text, int level = 2) {
    const std::string h = "h" + std::to_string(level < 1 ? 1 : level > 4 ? 4 : level);
    body_ += "<" + h + ">" + escape(text) + "</" + h + ">\n";
    return *this;
  }
  html_report& paragraph(const std::string& text) {
    body_ += "<p>" + escape(text) + "</p>\n";
    return *this;
  }
  /// A table; cells are text (escaped); `**x**` in a cell is shown bold, as in the markdown.
  html_report& table(const std::vector<std::string>& header,
                     const std::vector<std::vector<std::string>>& rows) {
    body_ += "<table>\n<thead><tr>";
    for (const auto& h : header) body_ += "<th>" + cell(h) + "</th>";
    body_ += "</tr></thead>\n<tbody>\n";
    for (const auto& r : rows) {
      body_ += "<tr>";
      for (const auto& c : r) body_ += "<td>" + cell(c) + "</td>";
      body_ += "</tr>\n";
    }
    body_ += "</tbody>\n</table>\n";
    ++tables_;
    return *this;
  }
  /// A GitHub-style markdown table (the `|`-separated lines `comparison_table` writes).
  html_report& markdown_table(const std::string& markdown) {
    std::vector<std::vector<std::string>> rows;
    std::size_t start = 0;
    while (start < markdown.size()) {
      std::size_t end = markdown.find('\n', start);
      if (end == std::string::npos) end = markdown.size();
      const std::string line = markdown.substr(start, end - start);
      start = end + 1;
      if (line.size() < 2 || line.front() != '|') continue;
      std::vector<std::string> cells;
      std::size_t p = 1;
      while (p < line.size()) {
        const std::size_t q = line.find('|', p);
        if (q == std::string::npos) break;
        std::string c = line.substr(p, q - p);
        while (!c.empty() && c.front() == ' ') c.erase(c.begin());
        while (!c.empty() && c.back() == ' ') c.pop_back();
        cells.push_back(c);
        p = q + 1;
      }
      const bool rule =
          !cells.empty() && cells.front().find_first_not_of("-:") == std::string::npos;
      if (!rule) rows.push_back(std::move(cells));
    }
    if (rows.empty()) throw input_error("eval::html_report::markdown_table", "no table rows");
    const std::vector<std::string> header = rows.front();
    rows.erase(rows.begin());
    return table(header, rows);
  }
  /// An image (relative path) with a caption.
  html_report& image(const std::string& src, const std::string& caption) {
    body_ += "<figure><img src=\"" + escape(src) + "\" alt=\"" + escape(caption) +
             "\"><figcaption>" + escape(caption) + "</figcaption></figure>\n";
    ++images_;
    return *this;
  }

  [[nodiscard]] std::size_t image_count() const noexcept { return images_; }
  [[nodiscard]] std::size_t table_count() const noexcept { return tables_; }

  [[nodiscard]] std::string to_html() const {
    return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
           escape(title_) +
           "</title>\n<style>\nbody{font-family:sans-serif;margin:2em;max-width:1400px}\n"
           "table{border-collapse:collapse;margin:1em 0;font-size:90%}\n"
           "th,td{border:1px solid #bbb;padding:3px 7px;text-align:right}\n"
           "th{background:#eee}td:first-child,td:nth-child(2){text-align:left}\n"
           "figure{display:inline-block;margin:1em;vertical-align:top}\n"
           "img{max-width:100%;border:1px solid #ddd}\n</style>\n</head>\n"
           "<body data-images-loaded=\"pending\">\n<h1>" +
           escape(title_) + "</h1>\n" + body_ +
           "<p id=\"image-status\"></p>\n<script>\n"
           "window.addEventListener('load', function () {\n"
           "  var imgs = document.getElementsByTagName('img'), ok = 0;\n"
           "  for (var i = 0; i < imgs.length; ++i)\n"
           "    if (imgs[i].complete && imgs[i].naturalWidth > 0) ++ok;\n"
           "  var s = ok + '/' + imgs.length;\n"
           "  document.body.setAttribute('data-images-loaded', s);\n"
           "  document.getElementById('image-status').textContent = s + ' images loaded';\n"
           "});\n</script>\n</body>\n</html>\n";
  }
  void save(const std::filesystem::path& file) const { detail::write_text_file(file, to_html()); }

  /// HTML-escapes `&<>"'`.
  [[nodiscard]] static std::string escape(const std::string& s) {
    std::string o;
    for (const char c : s) {
      switch (c) {
        case '&':
          o += "&amp;";
          break;
        case '<':
          o += "&lt;";
          break;
        case '>':
          o += "&gt;";
          break;
        case '"':
          o += "&quot;";
          break;
        case '\'':
          o += "&#39;";
          break;
        default:
          o += c;
      }
    }
    return o;
  }

 private:
  [[nodiscard]] static std::string cell(const std::string& c) {
    if (c.size() > 4 && c.rfind("**", 0) == 0 && c.substr(c.size() - 2) == "**")
      return "<b>" + escape(c.substr(2, c.size() - 4)) + "</b>";
    return escape(c);
  }

  std::string title_, body_;
  std::size_t images_ = 0, tables_ = 0;
};

}  // namespace radar_extract::eval
