// The viewer page as a person opens it: `strata run small -o DIR` writes DIR/view.html; headless Chromium
// (Debian's chromium) opens it from a file:// URL with every host unreachable. The page's self-test (the counts it
// writes into <body> once drawn) must match the map as loaded here, and its screenshot must show the colours of
// the layers the page lists. Needs chromium: fails under CI (CI=true) without it, skips elsewhere.
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "strata/io/scene_graph_json.h"
#include "test_data.h"

namespace fs = std::filesystem;

namespace strata {
namespace {

using nlohmann::json;

std::string chromium() {
  const char* env = std::getenv("STRATA_CHROMIUM");
  return env && *env ? env : "/usr/bin/chromium";
}

// Runs a shell command; its standard output, or the test fails.
std::string output(const std::string& command) {
  std::string out;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return out;
  char buffer[1 << 16];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.append(buffer, n);
  const int status = ::pclose(pipe);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << command << "\nexited with " << status;
  return out;
}

// The map: written by the ctest fixture viewer.map_small (`strata run small -o STRATA_VIEWER_MAP`).
const fs::path kMap = STRATA_VIEWER_MAP;

class ViewerInBrowser : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    work_ = fs::temp_directory_path() / ("strata_viewer_test_" + std::to_string(::getpid()));
    fs::create_directories(work_);
  }
  static void TearDownTestSuite() { fs::remove_all(work_); }

  void SetUp() override {
    if (!testing::fileExists(chromium())) {
      if (testing::runningInCi()) FAIL() << chromium() << " not found (CI=true): install Debian's chromium";
      GTEST_SKIP() << chromium() << " not found; install Debian's chromium or set STRATA_CHROMIUM";
    }
    ASSERT_TRUE(testing::fileExists((kMap / "view.html").string()))
        << "no " << kMap / "view.html"
        << ": the fixture viewer.map_small (strata run small -o) writes it";
  }

  // Chromium headless on the page, WebGL by SwiftShader, every host name unresolvable (the page needs no network).
  // `fragment` ("#...") is added to the page's URL.
  static std::string browser(const std::string& what, const std::string& fragment = "") {
    return chromium() + " --headless --no-sandbox --use-angle=swiftshader --enable-unsafe-swiftshader" +
           " --host-resolver-rules='MAP * ~NOTFOUND' --user-data-dir=" + (work_ / "profile").string() +
           " --window-size=1280,800 --virtual-time-budget=10000 " + what + " file://" + (kMap / "view.html").string() +
           fragment + " 2>/dev/null";
  }

  static std::map<std::string, std::string> bodyAttributes(const std::string& fragment = "") {
    const std::string dom = output(browser("--dump-dom", fragment));
    std::smatch body;
    std::map<std::string, std::string> attributes;
    if (!std::regex_search(dom, body, std::regex("<body([^>]*)>"))) return attributes;
    const std::string text = body[1].str();
    const std::regex attribute("data-([a-z-]+)=\"([^\"]*)\"");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), attribute); it != std::sregex_iterator(); ++it) {
      std::string value = (*it)[2].str();
      for (std::size_t at; (at = value.find("&quot;")) != std::string::npos;) value.replace(at, 6, "\"");
      attributes[(*it)[1].str()] = value;
    }
    return attributes;
  }

  static fs::path work_;
};

fs::path ViewerInBrowser::work_;

TEST_F(ViewerInBrowser, ItsSelfTestMatchesTheMap) {
  const auto attributes = bodyAttributes();
  ASSERT_EQ(attributes.count("ready"), 1u) << "no self-test in the page's DOM";
  ASSERT_EQ(attributes.at("ready"), "true") << "the page did not finish drawing";
  const SceneGraph map = loadSceneGraph((kMap / "scene_graph.json").string());
  std::size_t rooms = 0, walls = 0, keyframes = 0;
  for (Key r : map.nodes(Layer::Room)) rooms += map.findFootprint(r).has_value();
  for (Key p : map.nodes(Layer::Plane)) {
    const PlaneNode& plane = map.get<PlaneNode>(p);
    walls += plane.kind == PlaneKind::Wall && !plane.extent.isEmpty();
  }
  for (Key x : map.nodes(Layer::Pose)) keyframes += map.graph().contains(x);
  std::ifstream loops_file(kMap / "loops.json");
  std::size_t loops = 0;
  for (const json& loop : json::parse(loops_file)) loops += !loop.at("rejected").get<bool>();
  const json truth = json::parse(std::ifstream(kMap / "groundtruth/world.json"));

  EXPECT_EQ(attributes.at("floors"), std::to_string(map.nodes(Layer::Floor).size()));
  EXPECT_EQ(attributes.at("rooms"), std::to_string(rooms));
  EXPECT_EQ(attributes.at("walls"), std::to_string(walls));
  EXPECT_EQ(attributes.at("objects"), std::to_string(map.nodes(Layer::Object).size()));
  EXPECT_EQ(attributes.at("keyframes"), std::to_string(keyframes));
  EXPECT_EQ(attributes.at("loops"), std::to_string(loops));
  EXPECT_EQ(attributes.at("truth-rooms"), std::to_string(truth.at("rooms").size()));
  EXPECT_EQ(attributes.at("truth-objects"), std::to_string(truth.at("objects").size()));
  EXPECT_GT(rooms, 0u);
  EXPECT_GT(loops, 0u);
  EXPECT_GT(map.nodes(Layer::Object).size(), 0u);
}

TEST_F(ViewerInBrowser, HoveringOverARoomShowsItsAttributes) {
  // The page moves the pointer over the first room's node itself (#selftest-hover), through its own handler.
  const auto attributes = bodyAttributes("#selftest-hover");
  ASSERT_EQ(attributes.count("hover-kind"), 1u) << "the pointer found no node";
  EXPECT_EQ(attributes.at("hover-kind"), "room");
  const SceneGraph map = loadSceneGraph((kMap / "scene_graph.json").string());
  const Key room = Key::parse(attributes.at("hover-key"));
  ASSERT_TRUE(map.hasNode(room));
  EXPECT_EQ(room.layer(), Layer::Room);
  const std::string dom = output(browser("--dump-dom", "#selftest-hover"));
  const std::size_t info = dom.find("id=\"info\"");
  ASSERT_NE(info, std::string::npos);
  const std::string panel = dom.substr(info, dom.find("</div>", info) - info);
  EXPECT_NE(panel.find("<td>" + room.toString() + "</td>"), std::string::npos) << panel;
  EXPECT_NE(panel.find("<td>area</td>"), std::string::npos) << panel;
  char area[32];
  std::snprintf(area, sizeof area, "%.2f", map.area(room));
  EXPECT_NE(panel.find(area), std::string::npos) << "the panel should show the area " << area << ": " << panel;
}

int channel(const std::string& hex, int i) { return std::stoi(hex.substr(1 + 2 * i, 2), nullptr, 16); }

TEST_F(ViewerInBrowser, ItsScreenshotShowsTheLayers) {
  const auto attributes = bodyAttributes();
  ASSERT_EQ(attributes.count("colours"), 1u);
  const json colours = json::parse(attributes.at("colours"));
  const fs::path shot = kMap / "screenshot.png";  // kept, to be looked at
  output(browser("--screenshot=" + shot.string()));
  const cv::Mat image = cv::imread(shot.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty()) << "no screenshot";
  std::map<std::uint32_t, std::size_t> pixels;  // 0xRRGGBB -> count
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const cv::Vec3b p = image.at<cv::Vec3b>(y, x);
      ++pixels[(std::uint32_t{p[2]} << 16) | (std::uint32_t{p[1]} << 8) | p[0]];
    }
  }
  // The share of the pixels of a colour, within 2 per channel (a see-through layer's blend is rounded by the GPU).
  const auto share = [&](const std::string& hex) {
    std::size_t count = 0;
    for (const auto& [c, n] : pixels) {
      bool near = true;
      for (int i = 0; i < 3; ++i) near = near && std::abs(int((c >> (16 - 8 * i)) & 255) - channel(hex, i)) <= 2;
      if (near) count += n;
    }
    return static_cast<double>(count) / (image.rows * image.cols);
  };
  // Not blank: no colour covers nine tenths of it, and the map's own colours cover a good part.
  for (const auto& [colour, count] : pixels) EXPECT_LT(count, 0.9 * image.rows * image.cols) << std::hex << colour;
  EXPECT_GT(share(colours.at("walls")), 0.01) << "walls";
  EXPECT_GT(share(colours.at("floors")), 0.001) << "floors";
  EXPECT_GT(share(colours.at("keyframes")), 0.0005) << "keyframes";
  // A room shows in its colour, or through the see-through walls in front of it: one, or the two faces of one wall
  // (each face is a plane of the map).
  const double opacity = colours.at("wallOpacity").get<double>();
  const std::string wall = colours.at("wall").get<std::string>();
  const auto behindWall = [&](const std::string& room) {
    char hex[8];
    int c[3];
    for (int i = 0; i < 3; ++i) c[i] = int(std::lround(opacity * channel(wall, i) + (1 - opacity) * channel(room, i)));
    std::snprintf(hex, sizeof hex, "#%02x%02x%02x", c[0], c[1], c[2]);
    return std::string(hex);
  };
  std::size_t rooms_seen = 0, classes_seen = 0;
  for (const json& c : colours.at("rooms")) {
    const std::string room = c.get<std::string>();
    rooms_seen += share(room) + share(behindWall(room)) + share(behindWall(behindWall(room))) > 0.002;
  }
  for (const json& c : colours.at("objects")) classes_seen += share(c.get<std::string>()) > 0.0002;
  EXPECT_EQ(rooms_seen, colours.at("rooms").size()) << "a room's colour is missing from the screenshot";
  EXPECT_GE(classes_seen, colours.at("objects").size() / 2) << "most object classes should show";
}

}  // namespace
}  // namespace strata
