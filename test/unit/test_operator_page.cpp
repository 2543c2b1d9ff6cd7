// The status page's routes and command rules through StatusPage::handle (no socket, fake clock).
#include <gtest/gtest.h>

#include <vector>

#include "cotton_rover/operator_view/status_page.h"

namespace ov = cotton_rover::operator_view;

namespace {

const std::string kToken = "correct-horse-battery-staple";

struct Fixture {
  std::vector<ov::Command> calls;
  ov::CommandResult answer{true, true, "pause requested"};
  ov::StatusPageParams params;
  ov::RoverStatus status;

  ov::StatusPage page(const std::string& token = kToken) {
    return ov::StatusPage(params, token, [this](ov::Command c) {
      calls.push_back(c);
      return answer;
    });
  }
};

ov::HttpRequest post(const std::string& path, const std::string& authorization = "",
                     const std::string& client = "10.42.0.7") {
  ov::HttpRequest r;
  r.method = "POST";
  r.path = path;
  r.client = client;
  r.authorization = authorization;
  return r;
}

ov::HttpRequest get(const std::string& path) {
  ov::HttpRequest r;
  r.method = "GET";
  r.path = path;
  r.client = "10.42.0.7";
  return r;
}

std::string header(const ov::HttpResponse& r, const std::string& name) {
  for (const auto& h : r.headers)
    if (h.first == name) return h.second;
  return "";
}

}  // namespace

TEST(OperatorPage, ServesPageScriptAndStatus) {
  Fixture f;
  f.params.refresh_period = 0.5;
  auto page = f.page();
  const auto html = page.handle(get("/"), f.status, 0.0);
  EXPECT_EQ(html.status, 200);
  EXPECT_EQ(html.content_type, "text/html; charset=utf-8");
  EXPECT_NE(html.body.find("data-refresh-ms=\"500\""), std::string::npos);
  EXPECT_NE(html.body.find("software stop, beside the rover's\nphysical emergency stop, never instead of it"),
            std::string::npos);
  EXPECT_NE(html.body.find("<script src=\"/app.js\">"), std::string::npos);
  EXPECT_EQ(header(html, "Cache-Control"), "no-store");
  EXPECT_NE(header(html, "Content-Security-Policy").find("default-src 'self'"), std::string::npos);
  const auto js = page.handle(get("/app.js"), f.status, 0.0);
  EXPECT_EQ(js.status, 200);
  EXPECT_NE(js.body.find("fetch('/api/status'"), std::string::npos);
  const auto json = page.handle(get("/api/status"), f.status, 0.0);
  EXPECT_EQ(json.status, 200);
  EXPECT_EQ(json.content_type, "application/json");
  EXPECT_EQ(json.body.rfind("{\"control\":true,", 0), 0u);
  EXPECT_EQ(page.handle(get("/nothing"), f.status, 0.0).status, 404);
  EXPECT_EQ(page.handle(post("/api/status"), f.status, 0.0).status, 405);
  EXPECT_TRUE(f.calls.empty());
}

TEST(OperatorPage, ReadOnlyWithoutAToken) {
  Fixture f;
  auto page = f.page("");
  EXPECT_FALSE(page.control());
  EXPECT_NE(page.handle(get("/"), f.status, 0.0).body.find("data-control=\"0\""), std::string::npos);
  EXPECT_EQ(page.handle(get("/api/status"), f.status, 0.0).body.rfind("{\"control\":false,", 0), 0u);
  EXPECT_EQ(page.handle(post("/api/command/stop", "Bearer "), f.status, 0.0).status, 403);
  EXPECT_EQ(page.handle(post("/api/command/stop", "Bearer anything"), f.status, 0.0).status, 403);
  EXPECT_TRUE(f.calls.empty());
}

TEST(OperatorPage, CommandsNeedTheToken) {
  Fixture f;
  auto page = f.page();
  const auto none = page.handle(post("/api/command/pause"), f.status, 0.0);
  EXPECT_EQ(none.status, 401);
  EXPECT_EQ(header(none, "WWW-Authenticate"), "Bearer realm=\"cotton_rover\"");
  EXPECT_EQ(page.handle(post("/api/command/pause", "Bearer wrong"), f.status, 1.0).status, 401);
  EXPECT_TRUE(f.calls.empty());
  const auto ok = page.handle(post("/api/command/pause", "Bearer " + kToken), f.status, 2.0);
  EXPECT_EQ(ok.status, 200);
  EXPECT_EQ(ok.body, "pause: pause requested\n");
  ASSERT_EQ(f.calls.size(), 1u);
  EXPECT_EQ(f.calls[0], ov::Command::kPause);
  // The token never appears in an answer.
  EXPECT_EQ(ok.body.find(kToken), std::string::npos);
  // A form works too (the page without its script).
  auto form = post("/api/command/stop");
  form.content_type = "application/x-www-form-urlencoded";
  form.body = "token=" + kToken;
  EXPECT_EQ(page.handle(form, f.status, 3.0).status, 200);
  ASSERT_EQ(f.calls.size(), 2u);
  EXPECT_EQ(f.calls[1], ov::Command::kStop);
  // GET on a command, an unknown command.
  auto get_stop = get("/api/command/stop");
  get_stop.authorization = "Bearer " + kToken;
  EXPECT_EQ(page.handle(get_stop, f.status, 4.0).status, 405);
  EXPECT_EQ(page.handle(post("/api/command/reset", "Bearer " + kToken), f.status, 4.0).status, 404);
  EXPECT_EQ(f.calls.size(), 2u);
}

TEST(OperatorPage, WrongTokensAreRateLimitedPerClient) {
  Fixture f;
  f.params.max_wrong_tokens = 5;
  f.params.lockout = 60.0;
  auto page = f.page();
  double t = 100.0;
  for (int i = 0; i < 5; ++i) EXPECT_EQ(page.handle(post("/api/command/stop", "Bearer x"), f.status, t++).status, 401);
  const auto locked = page.handle(post("/api/command/stop", "Bearer x"), f.status, t);
  EXPECT_EQ(locked.status, 429);
  EXPECT_EQ(header(locked, "Retry-After"), "60");
  // Locked out: even the right token is refused, the harvest is not called.
  EXPECT_EQ(page.handle(post("/api/command/stop", "Bearer " + kToken), f.status, t + 1.0).status, 429);
  EXPECT_TRUE(f.calls.empty());
  // Another phone is not locked out.
  EXPECT_EQ(page.handle(post("/api/command/stop", "Bearer " + kToken, "10.42.0.8"), f.status, t + 1.0).status, 200);
  // After the lockout the first one may command again.
  EXPECT_EQ(page.handle(post("/api/command/stop", "Bearer " + kToken), f.status, t + 61.0).status, 200);
  EXPECT_EQ(f.calls.size(), 2u);
}

TEST(OperatorPage, UnreachableOrRefusingHarvest) {
  Fixture f;
  auto page = f.page();
  f.answer = {false, false, "/harvest/stop is not advertised"};
  const auto down = page.handle(post("/api/command/stop", "Bearer " + kToken), f.status, 0.0);
  EXPECT_EQ(down.status, 503);
  EXPECT_NE(down.body.find("not advertised"), std::string::npos);
  f.answer = {true, false, "not running"};
  EXPECT_EQ(page.handle(post("/api/command/resume", "Bearer " + kToken), f.status, 0.0).status, 409);
}
