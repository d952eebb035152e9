#pragma once
// One self-contained HTML page for an output folder of lagrsim (`lagrsim report DIR`): a run (a
// TrialLog), a regression suite, a sweep, the experiments, or the main job's out/default. Every
// Markdown table and text of the folder (rendered), every figure (PNG, embedded as a data URI,
// scaled down to `max_image_px` wide), and the scenario and seed of every TrialLog in it.
//
// What goes in, in this order:
//   1. a "Runs" table: every TrialLog folder (one with trial.yaml) at DIR or below it, with its
//      scenario, seed, locale, stops, duration and end; a TrialLog's own files are not walked
//      (its camera images would be hundreds of figures), except that DIR itself being a TrialLog
//      adds its first, middle and last stop's left image and class mask;
//   2. one section per folder that holds Markdown or PNG files, DIR first, then its subfolders in
//      sorted path order (folders and files whose names start with '.' are skipped): the folder's
//      Markdown files (report.md and summary.md first, then sorted), then its PNG figures not
//      already shown by an image link of that Markdown;
//   3. if the folder holds junit.xml, the number of test cases and failures it reports.
// The page's bytes depend only on the folder's contents (no dates, no absolute paths): the same
// folder gives the same page.
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

namespace lagr::report {

struct HtmlReportOptions {
  std::string title;       ///< "" = "lagrsim report: <folder name>"
  int max_image_px = 960;  ///< wider figures are scaled down (the full file is linked)
};

/// The page for `dir`; throws std::runtime_error naming the file for a folder that does not
/// exist, an unreadable Markdown file or a figure OpenCV cannot decode.
std::string HtmlReport(const std::filesystem::path& dir, const HtmlReportOptions& options = {});

/// The Markdown subset lagrsim writes, as HTML: ATX headings, paragraphs, pipe tables (with
/// column alignment), bullet lists (nested by indentation), fenced code, inline code, bold,
/// emphasis, links and images. `image` turns an image link's target into the src to use (e.g. a
/// data URI); it is given the target as written. Text is HTML-escaped.
std::string MarkdownToHtml(std::string_view markdown,
                           const std::function<std::string(const std::string&)>& image = {});

/// Base64 (RFC 4648, with padding) of `bytes`.
std::string Base64(std::string_view bytes);

}  // namespace lagr::report
