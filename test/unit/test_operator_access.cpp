// The status page's access rules without a network or a clock: the parameters, the constant-time
// token check, the token's sources, the wrong-token limiter with a fake clock.
#include <gtest/gtest.h>

#include "cotton_rover/common/params.h"
#include "cotton_rover/operator_view/access.h"

namespace ov = cotton_rover::operator_view;

TEST(OperatorAccess, DefaultsAreValidAndBindToLoopback) {
  ov::StatusPageParams p;
  EXPECT_TRUE(p.validate().empty()) << cotton_rover::common::joinErrors(p.validate());
  EXPECT_EQ(p.bind_address, "127.0.0.1");  // nothing outside the rover sees it until configured
  p.bind_address = "wlan0";
  ASSERT_EQ(p.validate().size(), 1u);
  EXPECT_NE(p.validate()[0].find("bind_address"), std::string::npos);
  p.bind_address = "10.42.0.1";
  p.port = 0;
  ASSERT_EQ(p.validate().size(), 1u);
  EXPECT_NE(p.validate()[0].find("port"), std::string::npos);
}

TEST(OperatorAccess, Ipv4Addresses) {
  for (const char* good : {"127.0.0.1", "0.0.0.0", "10.42.0.1", "192.168.255.254"})
    EXPECT_TRUE(ov::isIpv4Address(good)) << good;
  for (const char* bad : {"", "1.2.3", "1.2.3.4.5", "256.1.1.1", "1..2.3", "a.b.c.d", "1.2.3.4 ", "01234.1.1.1",
                          "localhost", "::1"})
    EXPECT_FALSE(ov::isIpv4Address(bad)) << bad;
}

TEST(OperatorAccess, ConstantTimeEquals) {
  const std::string token = "s3cret-token-0123456789";
  EXPECT_TRUE(ov::constantTimeEquals(token, token));
  EXPECT_FALSE(ov::constantTimeEquals("", token));
  EXPECT_FALSE(ov::constantTimeEquals(token + "x", token));  // longer
  EXPECT_FALSE(ov::constantTimeEquals(token.substr(0, token.size() - 1), token));  // a prefix
  std::string last = token;
  last.back() = 'X';
  EXPECT_FALSE(ov::constantTimeEquals(last, token));
  std::string first = token;
  first.front() = 'X';
  EXPECT_FALSE(ov::constantTimeEquals(first, token));
  // The token repeated to twice its length does not match (the cyclic index of the comparison).
  EXPECT_FALSE(ov::constantTimeEquals(token + token, token));
  EXPECT_FALSE(ov::constantTimeEquals("", ""));  // no token configured: nothing matches
  EXPECT_FALSE(ov::constantTimeEquals("anything", ""));
}

TEST(OperatorAccess, TokenFileText) {
  EXPECT_EQ(ov::tokenFromFileText("  abc def \r\nsecond line\n"), "abc def");
  EXPECT_EQ(ov::tokenFromFileText("\n"), "");
  EXPECT_EQ(ov::tokenFromFileText(""), "");
}

TEST(OperatorAccess, PresentedTokenFromHeaderOrFormOnly) {
  EXPECT_EQ(ov::presentedToken("Bearer abc", "", "").value_or("?"), "abc");
  EXPECT_EQ(ov::presentedToken("", "application/x-www-form-urlencoded", "x=1&token=a%2Bb+c").value_or("?"),
            "a+b c");
  EXPECT_EQ(ov::presentedToken("", "application/x-www-form-urlencoded; charset=UTF-8", "token=t").value_or("?"), "t");
  // The header wins over the form.
  EXPECT_EQ(ov::presentedToken("Bearer h", "application/x-www-form-urlencoded", "token=f").value_or("?"), "h");
  EXPECT_FALSE(ov::presentedToken("", "", "token=t"));  // a body that is not a form
  EXPECT_FALSE(ov::presentedToken("Basic abc", "", ""));
  EXPECT_FALSE(ov::presentedToken("", "application/x-www-form-urlencoded", "tokenx=t"));
  EXPECT_EQ(ov::formField("a=1&b=%zz", "b").value_or("?"), "%zz");  // bad escapes kept as they are
}

TEST(OperatorAccess, LimiterLocksOutAfterTooManyWrongTokens) {
  ov::StatusPageParams p;
  p.max_wrong_tokens = 3;
  p.wrong_token_window = 60.0;
  p.lockout = 30.0;
  ov::WrongTokenLimiter limiter(p);
  double t = 1000.0;
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(limiter.lockedFor("10.0.0.5", t), 0.0);
    limiter.recordFailure("10.0.0.5", t);
    t += 1.0;
  }
  EXPECT_EQ(limiter.lockedFor("10.0.0.5", t), 0.0);  // three allowed
  limiter.recordFailure("10.0.0.5", t);              // the fourth locks
  EXPECT_DOUBLE_EQ(limiter.lockedFor("10.0.0.5", t), 30.0);
  EXPECT_DOUBLE_EQ(limiter.lockedFor("10.0.0.5", t + 29.0), 1.0);
  EXPECT_EQ(limiter.lockedFor("10.0.0.6", t), 0.0);  // another client is not affected
  EXPECT_EQ(limiter.lockedFor("10.0.0.5", t + 30.0), 0.0);
}

TEST(OperatorAccess, LimiterForgetsOldFailuresAndSuccess) {
  ov::StatusPageParams p;
  p.max_wrong_tokens = 2;
  p.wrong_token_window = 10.0;
  ov::WrongTokenLimiter limiter(p);
  limiter.recordFailure("a", 0.0);
  limiter.recordFailure("a", 1.0);
  limiter.recordFailure("a", 12.0);  // the first two are out of the window: 1 in it
  EXPECT_EQ(limiter.lockedFor("a", 12.0), 0.0);
  limiter.recordSuccess("a");
  limiter.recordFailure("a", 13.0);
  limiter.recordFailure("a", 14.0);
  EXPECT_EQ(limiter.lockedFor("a", 14.0), 0.0);  // success cleared the one before
}

TEST(OperatorAccess, LimiterMemoryIsBounded) {
  ov::StatusPageParams p;
  p.max_clients = 4;
  p.max_wrong_tokens = 1;
  ov::WrongTokenLimiter limiter(p);
  limiter.recordFailure("locked", 0.0);
  limiter.recordFailure("locked", 0.0);
  ASSERT_GT(limiter.lockedFor("locked", 1.0), 0.0);
  for (int i = 0; i < 100; ++i) limiter.recordFailure("10.0.0." + std::to_string(i), 1.0 + i * 0.01);
  EXPECT_LE(limiter.clients(), 4u);
  EXPECT_GT(limiter.lockedFor("locked", 2.0), 0.0);  // a locked-out client is evicted last
}
