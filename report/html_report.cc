#include "report/html_report.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "core/atomic_file.h"
#include "core/format.h"
#include "triallog/trial_log.h"

namespace lagr::report {
namespace fs = std::filesystem;

namespace {

std::string Escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string Trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return std::string(s.substr(b, e - b + 1));
}

bool StartsWith(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }

// ---- inline Markdown -------------------------------------------------------------------------

using ImageFn = std::function<std::string(const std::string&)>;

std::string Inline(std::string_view s, const ImageFn& image);

// "[text](target)" starting at s[i] == '['; returns false when it is no link.
bool ParseLink(std::string_view s, size_t i, std::string& text, std::string& target, size_t& end) {
  const auto close = s.find("](", i);
  if (close == std::string_view::npos) return false;
  const auto paren = s.find(')', close + 2);
  if (paren == std::string_view::npos) return false;
  text = std::string(s.substr(i + 1, close - i - 1));
  target = std::string(s.substr(close + 2, paren - close - 2));
  end = paren + 1;
  return text.find('\n') == std::string::npos;
}

// Emphasis delimited by `mark` ("**" or "*") from s[i]: the closing mark must follow a non-space.
bool ParseDelimited(std::string_view s, size_t i, std::string_view mark, std::string& inner,
                    size_t& end) {
  const size_t start = i + mark.size();
  if (start >= s.size() || s[start] == ' ') return false;
  size_t close = s.find(mark, start);
  while (close != std::string_view::npos && s[close - 1] == ' ') close = s.find(mark, close + 1);
  if (close == std::string_view::npos || close == start) return false;
  inner = std::string(s.substr(start, close - start));
  end = close + mark.size();
  return true;
}

std::string Inline(std::string_view s, const ImageFn& image) {
  std::string out;
  size_t i = 0;
  while (i < s.size()) {
    const char c = s[i];
    std::string a, b;
    size_t end = 0;
    if (c == '`') {
      const auto close = s.find('`', i + 1);
      if (close != std::string_view::npos) {
        out += "<code>" + Escape(s.substr(i + 1, close - i - 1)) + "</code>";
        i = close + 1;
        continue;
      }
    } else if (c == '!' && i + 1 < s.size() && s[i + 1] == '[' && ParseLink(s, i + 1, a, b, end)) {
      const std::string src = image ? image(b) : b;
      out += "<img src=\"" + Escape(src) + "\" alt=\"" + Escape(a) + "\">";
      i = end;
      continue;
    } else if (c == '[' && ParseLink(s, i, a, b, end)) {
      out += "<a href=\"" + Escape(b) + "\">" + Inline(a, image) + "</a>";
      i = end;
      continue;
    } else if (StartsWith(s.substr(i), "**") && ParseDelimited(s, i, "**", a, end)) {
      out += "<strong>" + Inline(a, image) + "</strong>";
      i = end;
      continue;
    } else if (c == '*' && ParseDelimited(s, i, "*", a, end)) {
      out += "<em>" + Inline(a, image) + "</em>";
      i = end;
      continue;
    }
    out += Escape(std::string_view(&c, 1));
    ++i;
  }
  return out;
}

// ---- block Markdown --------------------------------------------------------------------------

bool IsHeading(std::string_view line, int& level, std::string& text) {
  level = 0;
  while (level < static_cast<int>(line.size()) && line[level] == '#') ++level;
  if (level == 0 || level > 6 || level >= static_cast<int>(line.size()) || line[level] != ' ')
    return false;
  text = Trim(line.substr(level + 1));
  return true;
}

// Cells of a pipe-table row; '|' inside backticks does not split.
std::vector<std::string> SplitRow(std::string_view line) {
  std::string t = Trim(line);
  if (!t.empty() && t.front() == '|') t.erase(0, 1);
  if (!t.empty() && t.back() == '|') t.pop_back();
  std::vector<std::string> cells;
  std::string cur;
  bool code = false;
  for (char c : t) {
    if (c == '`') code = !code;
    if (c == '|' && !code) {
      cells.push_back(Trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  cells.push_back(Trim(cur));
  return cells;
}

bool IsSeparatorRow(std::string_view line) {
  const std::string t = Trim(line);
  if (t.empty() || t.front() != '|') return false;
  for (const auto& cell : SplitRow(t)) {
    if (cell.empty()) return false;
    for (char c : cell)
      if (c != '-' && c != ':') return false;
  }
  return t.find('-') != std::string::npos;
}

bool IsTableStart(const std::vector<std::string>& lines, size_t i) {
  return Trim(lines[i]).starts_with("|") && i + 1 < lines.size() && IsSeparatorRow(lines[i + 1]);
}

std::string RenderTable(const std::vector<std::string>& lines, size_t& i, const ImageFn& image) {
  const auto header = SplitRow(lines[i]);
  std::vector<std::string> align;
  for (const auto& cell : SplitRow(lines[i + 1])) {
    const bool l = cell.front() == ':', r = cell.back() == ':';
    align.push_back(l && r ? " style=\"text-align:center\""
                    : r    ? " style=\"text-align:right\""
                           : "");
  }
  auto row = [&](const std::vector<std::string>& cells, const char* tag) {
    std::string s = "<tr>";
    for (size_t k = 0; k < cells.size(); ++k)
      s += std::string("<") + tag + (k < align.size() ? align[k] : "") + ">" +
           Inline(cells[k], image) + "</" + tag + ">";
    return s + "</tr>\n";
  };
  std::string out = "<table>\n<thead>" + row(header, "th") + "</thead>\n<tbody>\n";
  for (i += 2; i < lines.size() && Trim(lines[i]).starts_with("|"); ++i)
    out += row(SplitRow(lines[i]), "td");
  return out + "</tbody>\n</table>\n";
}

struct ListItem {
  int indent;
  bool ordered;
  std::string text;
};

bool IsListItem(std::string_view line, ListItem& item) {
  size_t k = 0;
  while (k < line.size() && line[k] == ' ') ++k;
  const std::string_view rest = line.substr(k);
  if (rest.size() >= 2 && (rest[0] == '-' || rest[0] == '*') && rest[1] == ' ') {
    item = {static_cast<int>(k), false, Trim(rest.substr(2))};
    return true;
  }
  size_t d = 0;
  while (d < rest.size() && std::isdigit(static_cast<unsigned char>(rest[d]))) ++d;
  if (d > 0 && d + 1 < rest.size() && rest[d] == '.' && rest[d + 1] == ' ') {
    item = {static_cast<int>(k), true, Trim(rest.substr(d + 2))};
    return true;
  }
  return false;
}

std::string RenderList(const std::vector<std::string>& lines, size_t& i, const ImageFn& image) {
  std::vector<ListItem> items;
  for (ListItem it; i < lines.size() && !Trim(lines[i]).empty(); ++i) {
    if (IsListItem(lines[i], it))
      items.push_back(it);
    else if (!items.empty())
      items.back().text += " " + Trim(lines[i]);  // a continuation line
  }
  std::string out;
  std::vector<const ListItem*> open;  // the open lists, innermost last
  for (const auto& it : items) {
    while (!open.empty() && it.indent < open.back()->indent) {
      out += open.back()->ordered ? "</li></ol>\n" : "</li></ul>\n";
      open.pop_back();
    }
    if (open.empty() || it.indent > open.back()->indent) {
      out += it.ordered ? "<ol>\n" : "<ul>\n";
      open.push_back(&it);
    } else {
      out += "</li>\n";
    }
    out += "<li>" + Inline(it.text, image);
  }
  for (; !open.empty(); open.pop_back())
    out += open.back()->ordered ? "</li></ol>\n" : "</li></ul>\n";
  return out;
}

bool StartsBlock(const std::vector<std::string>& lines, size_t i) {
  int level;
  std::string text;
  ListItem item;
  return IsHeading(lines[i], level, text) || StartsWith(Trim(lines[i]), "```") ||
         IsTableStart(lines, i) || IsListItem(lines[i], item);
}

std::vector<std::string> SplitLines(std::string_view s) {
  std::vector<std::string> lines;
  std::string cur;
  std::istringstream in{std::string(s)};
  while (std::getline(in, cur)) {
    if (!cur.empty() && cur.back() == '\r') cur.pop_back();
    lines.push_back(cur);
  }
  return lines;
}

// ---- figures ---------------------------------------------------------------------------------

struct Embedded {
  std::string uri;
  int width = 0, height = 0;            ///< as shown
  int full_width = 0, full_height = 0;  ///< of the file
};

std::string ReadFile(const fs::path& p) {
  bool ok = false;
  std::string bytes = core::ReadFileBytes(p, &ok);
  if (!ok) throw std::runtime_error(p.string() + ": cannot read the file");
  return bytes;
}

// The figure at `path` scaled to at most `max_px` wide, as PNG when that stays small (line art:
// tables, confusion matrices), otherwise as JPEG (photographs, spectrograms).
Embedded Embed(const fs::path& path, int max_px) {
  const std::string bytes = ReadFile(path);
  const std::vector<uchar> buf(bytes.begin(), bytes.end());
  cv::Mat img = cv::imdecode(buf, cv::IMREAD_COLOR);
  if (img.empty()) throw std::runtime_error(path.string() + ": not an image OpenCV can decode");
  Embedded e;
  e.full_width = img.cols;
  e.full_height = img.rows;
  if (img.cols > max_px) {
    cv::Mat small;
    const int h = std::max(1, static_cast<int>(std::lround(double(img.rows) * max_px / img.cols)));
    cv::resize(img, small, cv::Size(max_px, h), 0, 0, cv::INTER_AREA);
    img = small;
  }
  e.width = img.cols;
  e.height = img.rows;
  std::vector<uchar> out;
  cv::imencode(".png", img, out, {cv::IMWRITE_PNG_COMPRESSION, 6});
  std::string mime = "image/png";
  constexpr size_t kPngLimit = 300 * 1024;
  if (out.size() > kPngLimit) {
    cv::imencode(".jpg", img, out, {cv::IMWRITE_JPEG_QUALITY, 90});
    mime = "image/jpeg";
  }
  e.uri = "data:" + mime + ";base64," +
          Base64(std::string_view(reinterpret_cast<const char*>(out.data()), out.size()));
  return e;
}

std::string FigureHtml(const fs::path& file, const std::string& rel, int max_px) {
  const Embedded e = Embed(file, max_px);
  return "<figure><a href=\"" + Escape(rel) + "\"><img src=\"" + e.uri + "\" alt=\"" + Escape(rel) +
         "\" width=\"" + std::to_string(e.width) + "\" height=\"" + std::to_string(e.height) +
         "\"></a><figcaption>" + Escape(rel) + " (" + std::to_string(e.full_width) + " &times; " +
         std::to_string(e.full_height) + " px)</figcaption></figure>\n";
}

// ---- the folder walk -------------------------------------------------------------------------

std::string Rel(const fs::path& p, const fs::path& root) {
  const std::string r = p.lexically_relative(root).generic_string();
  return r.empty() ? "." : r;
}

bool Hidden(const fs::path& p) { return p.filename().string().starts_with("."); }

std::vector<fs::path> SortedEntries(const fs::path& dir) {
  std::vector<fs::path> v;
  for (const auto& e : fs::directory_iterator(dir))
    if (!Hidden(e.path())) v.push_back(e.path());
  std::sort(v.begin(), v.end());
  return v;
}

struct Section {
  fs::path dir;
  std::vector<fs::path> markdown, figures;
  bool junit = false;
};

void Walk(const fs::path& dir, const fs::path& root, std::vector<fs::path>& logs,
          std::vector<Section>& sections) {
  if (fs::exists(dir / "trial.yaml")) {
    logs.push_back(dir);
    return;
  }
  Section s{dir, {}, {}, fs::exists(dir / "junit.xml")};
  std::vector<fs::path> subdirs;
  for (const auto& p : SortedEntries(dir)) {
    if (fs::is_directory(p))
      subdirs.push_back(p);
    else if (p.extension() == ".md")
      s.markdown.push_back(p);
    else if (p.extension() == ".png")
      s.figures.push_back(p);
  }
  // report.md and summary.md lead their folder.
  std::stable_partition(s.markdown.begin(), s.markdown.end(), [](const fs::path& p) {
    return p.filename() == "report.md" || p.filename() == "summary.md";
  });
  if (!s.markdown.empty() || !s.figures.empty() || s.junit) sections.push_back(s);
  for (const auto& d : subdirs) Walk(d, root, logs, sections);
}

std::string RunsTable(const std::vector<fs::path>& logs, const fs::path& root) {
  std::string out =
      "<h2 id=\"runs\">Runs</h2>\n<table>\n<thead><tr><th>log</th><th>scenario</th><th>seed</th>"
      "<th>locale</th><th>stops</th><th>duration (s)</th><th>end</th><th>stops with images</th>"
      "</tr></thead>\n<tbody>\n";
  for (const auto& dir : logs) {
    const triallog::TrialLog log = triallog::ReadTrialLog(dir.string());
    out += "<tr><td>" + Escape(Rel(dir, root)) + "</td><td>" +
           Escape(log.scenario.empty() ? "NA" : log.scenario) + "</td><td>" +
           (log.scenario.empty() ? std::string("NA") : std::to_string(log.seed)) + "</td><td>" +
           Escape(log.locale_id) + " (" + Escape(log.locale_role) + ")</td><td>" +
           std::to_string(log.stops.size()) + "</td><td>" + core::Fixed(log.duration_s, 1) +
           "</td><td>" + Escape(log.end_reason) + "</td><td>" + std::to_string(log.extero.size()) +
           "</td></tr>\n";
  }
  return out + "</tbody>\n</table>\n";
}

// DIR being a TrialLog: its first, middle and last stop's left image and class mask.
std::string StopFigures(const fs::path& dir, int max_px) {
  const triallog::TrialLog log = triallog::ReadTrialLog(dir.string());
  std::set<size_t> picks;
  const size_t n = log.extero.size();
  if (n > 0) picks = {0, n / 2, n - 1};
  std::string out;
  for (size_t k : picks) {
    const auto& e = log.extero[k];
    out += "<h3>stop " + std::to_string(e.stop) + "</h3>\n<div class=\"figures\">\n";
    for (const std::string& f : {e.left, e.left_label})
      if (!f.empty()) out += FigureHtml(dir / f, f, max_px / 2);
    out += "</div>\n";
  }
  return out.empty() ? out : "<h2 id=\"stops\">Stops</h2>\n" + out;
}

std::string JunitSummary(const fs::path& file) {
  const std::string xml = ReadFile(file);
  auto count = [&](std::string_view tag) {
    size_t n = 0;
    for (size_t p = xml.find(tag); p != std::string::npos; p = xml.find(tag, p + 1)) ++n;
    return n;
  };
  const size_t cases = count("<testcase"), failures = count("<failure");
  return "<p class=\"junit " + std::string(failures ? "fail" : "pass") +
         "\">junit.xml: " + std::to_string(cases) + " test cases, " + std::to_string(failures) +
         " failures</p>\n";
}

std::string SectionId(const std::string& rel) {
  std::string id = "s-";
  for (char c : rel) id += std::isalnum(static_cast<unsigned char>(c)) ? c : '-';
  return id;
}

// A section's heading: its path below the folder, or the folder's own name for the top.
std::string SectionName(const fs::path& dir, const fs::path& root) {
  const std::string rel = Rel(dir, root);
  return rel == "." ? root.filename().string() + " (top)" : rel;
}

std::string SectionHtml(const Section& s, const fs::path& root, int max_px) {
  const std::string rel = Rel(s.dir, root);
  std::string out = "<section>\n<h2 id=\"" + SectionId(rel) + "\">" +
                    Escape(SectionName(s.dir, root)) + "</h2>\n";
  std::set<fs::path> shown;
  for (const auto& md : s.markdown) {
    const auto image = [&](const std::string& target) -> std::string {
      const fs::path p = (s.dir / target).lexically_normal();
      if (target.find("://") != std::string::npos || !fs::is_regular_file(p)) return target;
      shown.insert(p);
      return Embed(p, max_px).uri;
    };
    out += "<article class=\"md\"><p class=\"file\">" + Escape(Rel(md, root)) + "</p>\n" +
           MarkdownToHtml(ReadFile(md), image) + "</article>\n";
  }
  if (s.junit) out += JunitSummary(s.dir / "junit.xml");
  std::string figs;
  for (const auto& f : s.figures)
    if (!shown.count(f.lexically_normal())) figs += FigureHtml(f, Rel(f, root), max_px);
  if (!figs.empty()) out += "<div class=\"figures\">\n" + figs + "</div>\n";
  return out + "</section>\n";
}

constexpr const char* kStyle =
    "body{font-family:sans-serif;margin:2em auto;max-width:1400px;padding:0 1em;color:#222}"
    "table{border-collapse:collapse;margin:0.5em 0 1em}"
    "th,td{border:1px solid #bbb;padding:2px 6px;font-size:0.9em}th{background:#eee}"
    "figure{display:inline-block;margin:0.5em;vertical-align:top}"
    "figcaption{font-size:0.8em;color:#555}img{max-width:100%;height:auto}"
    "p.file{font-size:0.8em;color:#777;margin-bottom:0}section{border-top:2px solid #ccc}"
    "p.junit.fail{color:#b00;font-weight:bold}p.junit.pass{color:#070}"
    "code{background:#f4f4f4;padding:0 2px}pre{background:#f4f4f4;padding:0.5em;overflow:auto}";

// Marks the page once loaded: how many images decoded and how many tables there are (read by
// the headless-browser test, harmless otherwise).
constexpr const char* kScript =
    "<script>window.addEventListener('load',function(){var im=Array.prototype.slice.call("
    "document.images);var ok=im.filter(function(i){return i.complete&&i.naturalWidth>0;}).length;"
    "document.body.setAttribute('data-images',ok+'/'+im.length);"
    "document.body.setAttribute('data-tables',String(document.querySelectorAll('table').length));"
    "});</script>\n";

}  // namespace

std::string Base64(std::string_view bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const uint32_t v =
        (uint8_t(bytes[i]) << 16) | (uint8_t(bytes[i + 1]) << 8) | uint8_t(bytes[i + 2]);
    for (int k = 18; k >= 0; k -= 6) out += kAlphabet[(v >> k) & 63];
  }
  if (i < bytes.size()) {
    uint32_t v = uint8_t(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= uint8_t(bytes[i + 1]) << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string MarkdownToHtml(std::string_view markdown, const ImageFn& image) {
  const auto lines = SplitLines(markdown);
  std::string out;
  for (size_t i = 0; i < lines.size();) {
    const std::string t = Trim(lines[i]);
    int level;
    std::string text;
    ListItem item;
    if (t.empty()) {
      ++i;
    } else if (StartsWith(t, "```")) {
      std::string code;
      for (++i; i < lines.size() && !StartsWith(Trim(lines[i]), "```"); ++i)
        code += lines[i] + "\n";
      if (i < lines.size()) ++i;
      out += "<pre><code>" + Escape(code) + "</code></pre>\n";
    } else if (IsHeading(t, level, text)) {
      const std::string h = "h" + std::to_string(std::min(6, level + 1));  // h1 is the page's
      out += "<" + h + ">" + Inline(text, image) + "</" + h + ">\n";
      ++i;
    } else if (IsTableStart(lines, i)) {
      out += RenderTable(lines, i, image);
    } else if (IsListItem(lines[i], item)) {
      out += RenderList(lines, i, image);
    } else {
      std::string para = t;
      for (++i; i < lines.size() && !Trim(lines[i]).empty() && !StartsBlock(lines, i); ++i)
        para += " " + Trim(lines[i]);
      out += "<p>" + Inline(para, image) + "</p>\n";
    }
  }
  return out;
}

std::string HtmlReport(const fs::path& dir, const HtmlReportOptions& options) {
  if (!fs::is_directory(dir)) throw std::runtime_error(dir.string() + ": no such folder");
  const fs::path root = fs::absolute(dir).lexically_normal();
  std::string name = root.filename().string();
  if (name.empty()) name = root.parent_path().filename().string();
  const std::string title = options.title.empty() ? "lagrsim report: " + name : options.title;
  std::vector<fs::path> logs;
  std::vector<Section> sections;
  Walk(root, root, logs, sections);
  std::string body;
  if (!logs.empty()) body += RunsTable(logs, root);
  if (logs.size() == 1 && logs[0] == root) body += StopFigures(root, options.max_image_px);
  std::string toc = "<nav><ul>\n";
  if (!logs.empty()) toc += "<li><a href=\"#runs\">Runs</a></li>\n";
  for (const auto& s : sections) {
    const std::string rel = Rel(s.dir, root);
    toc += "<li><a href=\"#" + SectionId(rel) + "\">" + Escape(SectionName(s.dir, root)) +
           "</a></li>\n";
    body += SectionHtml(s, root, options.max_image_px);
  }
  toc += "</ul></nav>\n";
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
         Escape(title) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n<h1>" +
         Escape(title) + "</h1>\n" + toc + body + kScript + "</body>\n</html>\n";
}

}  // namespace lagr::report
