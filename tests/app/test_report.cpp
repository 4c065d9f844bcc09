// report.html in a real browser (issue 19): `fdslam run --report` on a short synthetic sequence, the page
// opened from disk by headless Chromium. The page must finish (data-status "ready") with no JavaScript
// error, and each plot and the 3-D canvas must have drawn: in the page's own pixel count and in the
// screenshot, where each figure's region must differ from its background.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cli_test_util.hpp"
#include "fdslam/report/mesh_decimation.hpp"
#include "test_data.hpp"

namespace fdslam::app {
namespace {

using testing::cli;

/// The shell command's stdout (and its exit status).
std::string capture(const std::string& command, int& status) {
  std::array<char, 4096> buffer{};
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return out;
  while (std::size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe)) out.append(buffer.data(), n);
  status = pclose(pipe);
  return out;
}

std::string chromium_binary() {
  for (const char* name : {"chromium", "chromium-browser", "google-chrome"}) {
    int status = 0;
    const std::string path = capture(std::string("command -v ") + name + " 2>/dev/null", status);
    if (status == 0 && !path.empty()) return path.substr(0, path.find('\n'));
  }
  return "";
}

/// Headless Chromium on `url` with software WebGL; `what` is --dump-dom or --screenshot=FILE. Its log
/// (console messages among them) goes to `log`.
std::string headless(const std::string& chromium, const std::string& what, const std::string& url,
                     const std::string& log, int& status) {
  const std::string command =
      "'" + chromium +
      "' --headless --no-sandbox --disable-dev-shm-usage --use-angle=swiftshader "
      "--enable-unsafe-swiftshader --hide-scrollbars --window-size=1000,2800 "
      "--force-device-scale-factor=1 --virtual-time-budget=20000 --enable-logging=stderr "
      "--v=0 " +
      what + " '" + url + "' 2>'" + log + "'";
  return capture(command, status);
}

/// data-NAME="..." of the element with id `id` in the dumped DOM ("" when absent).
std::string attribute(const std::string& dom, const std::string& id, const std::string& name) {
  const std::regex tag("<[^>]*id=\"" + id + "\"[^>]*>");
  std::smatch m;
  if (!std::regex_search(dom, m, tag)) return "";
  const std::string element = m.str();
  const std::regex value("data-" + name + "=\"([^\"]*)\"");
  std::smatch v;
  return std::regex_search(element, v, value) ? v[1].str() : "";
}

std::string body_attribute(const std::string& dom, const std::string& name) {
  std::smatch m;
  if (!std::regex_search(dom, m, std::regex("<body[^>]*data-" + name + "=\"([^\"]*)\""))) return "";
  return m[1].str();
}

/// Fraction of the region's pixels that differ from `background` (BGR) by more than a few levels.
double drawn_fraction(const cv::Mat& image, const cv::Rect& region, const cv::Vec3b& background) {
  const cv::Rect r = region & cv::Rect(0, 0, image.cols, image.rows);
  if (r.area() == 0) return 0.0;
  std::size_t drawn = 0;
  for (int y = r.y; y < r.y + r.height; ++y)
    for (int x = r.x; x < r.x + r.width; ++x) {
      const cv::Vec3b p = image.at<cv::Vec3b>(y, x);
      if (std::abs(p[0] - background[0]) + std::abs(p[1] - background[1]) + std::abs(p[2] - background[2]) >
          24)
        ++drawn;
    }
  return double(drawn) / double(r.area());
}

/// `fdslam run --report` on the first `frames` frames of a 160x120 synthetic sequence in `tmp`, with
/// `options` added; expects `exit_code` and the report line. Returns the page's file:// URL.
std::string run_with_report(const fdslam::testing::TempDir& tmp, const char* frames,
                            const std::vector<std::string>& options, int exit_code) {
  const std::string seq = tmp / "seq", out = tmp / "run";
  EXPECT_EQ(cli({"synth", seq, "--first", frames, "--width", "160", "--height", "120", "--noise", "off"}), 0);
  std::vector<std::string> args = {"run", seq, "--out", out, "--report"};
  args.insert(args.end(), options.begin(), options.end());
  std::string text, err;
  EXPECT_EQ(cli(args, &text, &err), exit_code) << err;
  EXPECT_NE(text.find("report: " + out + "/report.html"), std::string::npos) << text << err;
  return "file://" + out + "/report.html";
}

/// The page as headless Chromium leaves it, which must have finished with no error.
std::string ready_dom(const std::string& chromium, const std::string& url, const std::string& log) {
  int status = 0;
  const std::string dom = headless(chromium, "--dump-dom", url, log, status);
  EXPECT_EQ(status, 0) << "chromium --dump-dom failed";
  EXPECT_EQ(body_attribute(dom, "status"), "ready") << "the page did not finish";
  EXPECT_EQ(body_attribute(dom, "errors"), "0") << dom.substr(0, 2000);
  return dom;
}

TEST(Report, TheRunReportDrawsInHeadlessChromium) {
  const std::string chromium = chromium_binary();
  ASSERT_FALSE(chromium.empty()) << "headless Chromium not found: scripts/install_deps.sh installs it";
  fdslam::testing::TempDir tmp;
  const std::string url = run_with_report(tmp, "30", {}, 0);
  const std::string dom = ready_dom(chromium, url, tmp / "dom.log");
  const std::string log = testing::read_text(tmp / "dom.log");
  EXPECT_EQ(log.find("Uncaught"), std::string::npos) << log;
  int status = 0;
  for (const char* id : {"top", "error", "timing", "memory", "view3d"}) {
    SCOPED_TRACE(id);
    EXPECT_GT(std::atol(attribute(dom, id, "drawn").c_str()), 2000) << "the page counts its drawn pixels";
  }

  ASSERT_EQ(headless(chromium, "--screenshot=" + tmp / "page.png", url, tmp / "shot.log", status), "");
  ASSERT_EQ(status, 0) << "chromium --screenshot failed";
  const cv::Mat shot = cv::imread(tmp / "page.png", cv::IMREAD_COLOR);
  ASSERT_FALSE(shot.empty());
  std::cout << "screenshot " << shot.cols << "x" << shot.rows << "\n";
  for (const char* id : {"top", "error", "timing", "memory", "view3d"}) {
    SCOPED_TRACE(id);
    int x = 0, y = 0, w = 0, h = 0;
    ASSERT_EQ(std::sscanf(attribute(dom, id, "rect").c_str(), "%d,%d,%d,%d", &x, &y, &w, &h), 4);
    const cv::Rect inner(x + 2, y + 2, w - 4, h - 4);  // inside the border
    const cv::Vec3b background =
        std::string(id) == "view3d" ? cv::Vec3b(0xf4, 0xf4, 0xf4) : cv::Vec3b(255, 255, 255);
    const double drawn = drawn_fraction(shot, inner, background);
    std::cout << id << ": " << w << "x" << h << " at " << x << "," << y << ", " << 100.0 * drawn
              << " % of the pixels drawn\n";
    EXPECT_GT(drawn, 0.01) << "blank in the screenshot";
    if (std::string(id) == "view3d") {
      EXPECT_GT(drawn, 0.05) << "the mesh fills part of the view";
    }
  }
}

// A run that failed (no frame has depth in range: exit 3) still gets its report, which says so and draws.
TEST(Report, AFailedRunGetsAReportToo) {
  const std::string chromium = chromium_binary();
  ASSERT_FALSE(chromium.empty()) << "headless Chromium not found: scripts/install_deps.sh installs it";
  fdslam::testing::TempDir tmp;
  const std::string url = run_with_report(tmp, "5", {"--depth-scale", "50"}, 3);
  const std::string dom = ready_dom(chromium, url, tmp / "dom.log");
  EXPECT_NE(dom.find("status failed"), std::string::npos) << "the page says the run failed";
}

TEST(Report, ARunFolderWithoutStatsIsNamed) {
  fdslam::testing::TempDir tmp;
  std::string err;
  EXPECT_EQ(cli({"report", tmp.path().string()}, nullptr, &err), 2);
  EXPECT_NE(err.find("no stats.json"), std::string::npos) << err;
  std::ofstream(tmp / "stats.json") << "{ not json";
  EXPECT_EQ(cli({"report", tmp.path().string()}, nullptr, &err), 2);
  EXPECT_NE(err.find("stats.json: malformed"), std::string::npos) << err;
  std::ofstream(tmp / "stats.json") << "{}";
  EXPECT_EQ(cli({"report", tmp.path().string()}, nullptr, &err), 2);
  EXPECT_NE(err.find("no timing.csv"), std::string::npos) << err;
  std::ofstream(tmp / "timing.csv") << "frame,timestamp\n1,x\n";
  EXPECT_EQ(cli({"report", tmp.path().string()}, nullptr, &err), 2);
  EXPECT_NE(err.find("timing.csv:2"), std::string::npos) << err;
}

// Vertex clustering keeps the surface where it was and the triangle count under the cap.
TEST(Report, DecimationKeepsTheSurfaceUnderTheTriangleCap) {
  TriangleMesh grid;  // a 1 m x 1 m plane at z = 2, 201 x 201 vertices
  const int n = 201;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      grid.vertices.emplace_back(x / 200.0f, y / 200.0f, 2.0f);
      grid.colours.emplace_back(std::uint8_t(x), 100, 50);
    }
  for (int y = 0; y + 1 < n; ++y)
    for (int x = 0; x + 1 < n; ++x) {
      const int i = y * n + x;
      grid.triangles.emplace_back(i, i + 1, i + n);
      grid.triangles.emplace_back(i + 1, i + n + 1, i + n);
    }
  const TriangleMesh small = report::decimate(grid, 5000);
  EXPECT_LE(small.triangles.size(), 5000u);
  EXPECT_GT(small.triangles.size(), 1000u);
  ASSERT_EQ(small.colours.size(), small.vertices.size());
  for (const auto& v : small.vertices) {
    EXPECT_NEAR(v.z(), 2.0f, 1e-5f);
    EXPECT_GE(v.x(), -1e-6f);
    EXPECT_LE(v.x(), 1.0f + 1e-6f);
  }
  for (const auto& t : small.triangles) {
    EXPECT_NE(t.x(), t.y());
    EXPECT_NE(t.y(), t.z());
  }
  EXPECT_EQ(report::decimate(grid, grid.triangles.size()).triangles.size(), grid.triangles.size());
}

}  // namespace
}  // namespace fdslam::app
