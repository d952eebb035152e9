// report/html_report.h: the Markdown subset, Base64, and the page of a folder (what is walked,
// what is embedded, what is skipped). The page in a real browser: tests/report/report_cli.sh.
#include "report/html_report.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <regex>

namespace fs = std::filesystem;
using lagr::report::Base64;
using lagr::report::HtmlReport;
using lagr::report::MarkdownToHtml;

namespace {

size_t Count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

void Write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

void WriteFigure(const fs::path& p, int w, int h, bool noisy) {
  fs::create_directories(p.parent_path());
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(30, 120, 200));
  if (noisy) cv::randu(img, cv::Scalar::all(0), cv::Scalar::all(255));
  ASSERT_TRUE(cv::imwrite(p.string(), img));
}

class HtmlReportFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() /
        ("lagr_html_report_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

}  // namespace

TEST(Base64, Rfc4648Vectors) {
  EXPECT_EQ(Base64(""), "");
  EXPECT_EQ(Base64("f"), "Zg==");
  EXPECT_EQ(Base64("fo"), "Zm8=");
  EXPECT_EQ(Base64("foo"), "Zm9v");
  EXPECT_EQ(Base64("foob"), "Zm9vYg==");
  EXPECT_EQ(Base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(Base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(Base64(std::string("\xff\x00\x10", 3)), "/wAQ");
}

TEST(MarkdownToHtml, TablesWithAlignmentAndInlineMarkup) {
  const std::string html = MarkdownToHtml(
      "# Title\n\nSome *text* with `a|b` and **bold** & <tags>.\n\n"
      "| class | recall |\n|---|---:|\n| grass | 0.81 |\n| `x|y` | 1.00 |\n\nafter\n");
  EXPECT_NE(html.find("<h2>Title</h2>"), std::string::npos) << html;
  EXPECT_NE(html.find("<em>text</em>"), std::string::npos) << html;
  EXPECT_NE(html.find("<code>a|b</code>"), std::string::npos) << html;
  EXPECT_NE(html.find("<strong>bold</strong> &amp; &lt;tags&gt;."), std::string::npos) << html;
  EXPECT_EQ(Count(html, "<table>"), 1u);
  EXPECT_EQ(Count(html, "<tr>"), 3u);
  EXPECT_NE(html.find("<td style=\"text-align:right\">0.81</td>"), std::string::npos) << html;
  EXPECT_NE(html.find("<td><code>x|y</code></td>"), std::string::npos) << html;
  EXPECT_NE(html.find("<p>after</p>"), std::string::npos) << html;
}

TEST(MarkdownToHtml, NestedListsCodeLinksAndImages) {
  const std::string html = MarkdownToHtml(
      "- one\n  - inner\n    more\n- two\n\n1. first\n2. second\n\n```\n<raw> *x*\n```\n"
      "[a link](other.md) and ![fig](f.png)\n",
      [](const std::string& t) { return "data:" + t; });
  EXPECT_EQ(Count(html, "<ul>"), 2u) << html;
  EXPECT_EQ(Count(html, "</ul>"), 2u) << html;
  EXPECT_EQ(Count(html, "<li>"), 5u) << html;
  EXPECT_NE(html.find("<li>inner more"), std::string::npos) << html;
  EXPECT_EQ(Count(html, "<ol>"), 1u) << html;
  EXPECT_NE(html.find("<pre><code>&lt;raw&gt; *x*\n</code></pre>"), std::string::npos) << html;
  EXPECT_NE(html.find("<a href=\"other.md\">a link</a>"), std::string::npos) << html;
  EXPECT_NE(html.find("<img src=\"data:f.png\" alt=\"fig\">"), std::string::npos) << html;
}

TEST(MarkdownToHtml, LoneStarsAndPipesStayText) {
  const std::string html = MarkdownToHtml("2 * 3 = 6, a | b, p²\n");
  EXPECT_EQ(html, "<p>2 * 3 = 6, a | b, p²</p>\n");
}

TEST_F(HtmlReportFolder, EmbedsEveryFigureAndTableAndListsTheLogs) {
  Write(dir_ / "summary.md", "# Summary\n\n| a | b |\n|---|---|\n| 1 | 2 |\n");
  Write(dir_ / "exp" / "report.md", "# Exp\n\n![conf](conf.png)\n\n| c |\n|---|\n| 3 |\n");
  Write(dir_ / "exp" / "notes.md", "plain\n");
  WriteFigure(dir_ / "exp" / "conf.png", 40, 30, false);
  WriteFigure(dir_ / "exp" / "photo.png", 2000, 500, true);
  WriteFigure(dir_ / "figures" / "spec.png", 100, 80, false);
  WriteFigure(dir_ / ".hidden" / "skip.png", 10, 10, false);
  fs::create_directories(dir_ / "logs");
  fs::copy(fs::path(LAGR_TEST_DATA) / "triallog_min", dir_ / "logs" / "handmade",
           fs::copy_options::recursive);
  WriteFigure(dir_ / "logs" / "handmade" / "inside_a_log.png", 10, 10, false);
  Write(dir_ / "regress" / "junit.xml",
        "<testsuites><testsuite><testcase name=\"a\"/><testcase name=\"b\"><failure "
        "message=\"x\"/></testcase></testsuite></testsuites>");

  const std::string html = HtmlReport(dir_);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  // Three figures: conf.png once (through its Markdown link), photo.png, spec.png; none from the
  // hidden folder or from inside the TrialLog.
  EXPECT_EQ(Count(html, "<img src=\"data:image/"), 3u) << "figures embedded";
  EXPECT_EQ(Count(html, "conf.png"), 0u) << "the linked figure is not shown a second time";
  EXPECT_EQ(html.find("skip.png"), std::string::npos);
  EXPECT_EQ(html.find("inside_a_log.png"), std::string::npos);
  // The wide noisy photograph is scaled to 960 px and sent as JPEG; the flat figures as PNG.
  EXPECT_NE(html.find("width=\"960\" height=\"240\""), std::string::npos);
  EXPECT_NE(html.find("(2000 &times; 500 px)"), std::string::npos);
  EXPECT_EQ(Count(html, "data:image/jpeg"), 1u);
  EXPECT_EQ(Count(html, "data:image/png"), 2u);
  // Tables: two of the Markdown files plus the Runs table.
  EXPECT_EQ(Count(html, "<table>"), 3u);
  EXPECT_NE(html.find("<td>logs/handmade</td><td>NA</td><td>NA</td><td>handmade (current)</td>"),
            std::string::npos)
      << html.substr(0, 3000);
  EXPECT_NE(html.find("junit.xml: 2 test cases, 1 failures"), std::string::npos);
  // Sections in sorted order, summary first in its folder; report.md before notes.md.
  const auto root = html.find("id=\"s--\"");
  const auto exp = html.find("id=\"s-exp\"");
  const auto figs = html.find("id=\"s-figures\"");
  ASSERT_NE(root, std::string::npos);
  EXPECT_LT(root, exp);
  EXPECT_LT(exp, figs);
  EXPECT_LT(html.find("exp/report.md"), html.find("exp/notes.md"));
  // No absolute path, and the same folder gives the same bytes.
  EXPECT_EQ(html.find(dir_.string()), std::string::npos);
  EXPECT_EQ(html, HtmlReport(dir_));
}

TEST_F(HtmlReportFolder, BadInputsNameTheFile) {
  EXPECT_THROW(
      {
        try {
          HtmlReport(dir_ / "missing");
        } catch (const std::runtime_error& e) {
          EXPECT_NE(std::string(e.what()).find("missing: no such folder"), std::string::npos);
          throw;
        }
      },
      std::runtime_error);
  Write(dir_ / "broken.png", "not a png");
  try {
    HtmlReport(dir_);
    FAIL() << "a broken figure was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("broken.png: not an image OpenCV can decode"),
              std::string::npos)
        << e.what();
  }
}
