// gpsd JSON reports -> GpsFix (no gpsd, no roscore): quality, covariance sources, garbage, health.
#include <gtest/gtest.h>

#include <cmath>

#include "cotton_rover/common/params.h"
#include "cotton_rover/gps/gpsd_client.h"
#include "cotton_rover/gps/gpsd_reports.h"
#include "cotton_rover/gps/json.h"

namespace cg = cotton_rover::gps;

namespace {

// As gpsd 3.22 writes them for an RTK receiver (GGA quality 4 / 5, GST, no GSA).
const char* kRtkTpv =
    R"({"class":"TPV","device":"/dev/pts/3","status":3,"mode":3,"time":"2026-12-17T12:00:01.000Z",)"
    R"("ept":0.005,"lat":33.580600000,"lon":-101.855294608,"altHAE":976.0000,"altMSL":1000.0000,)"
    R"("alt":1000.0000,"track":90.0000,"speed":0.500,"eph":13.300,"dgpsAge":1.0,"dgpsSta":1})";
const char* kFloatTpv =
    R"({"class":"TPV","device":"/dev/pts/3","status":4,"mode":3,"lat":33.5806,"lon":-101.8552,"altHAE":976.0,"eph":13.3})";
const char* kGst =
    R"({"class":"GST","device":"/dev/pts/3","time":"2026-12-17T12:00:01.000Z","rms":0.012,"major":0.012,)"
    R"("minor":0.012,"orient":0.000,"lat":0.012,"lon":0.015,"alt":0.024})";
const char* kNoFixTpv = R"({"class":"TPV","device":"/dev/pts/3","mode":1,"time":"2026-12-17T12:00:09.000Z","ept":0.005})";

cg::GpsParams params() {
  cg::GpsParams p;
  EXPECT_TRUE(p.validate().empty());
  return p;
}

}  // namespace

TEST(GpsJson, ParsesGpsdObjects) {
  const auto v = cg::parseJson(R"({"a":[1,-2.5e1,true,null,{"b":"x\"y\u0041"}],"c":{}})");
  ASSERT_TRUE(v);
  ASSERT_EQ(v->find("a")->array.size(), 5u);
  EXPECT_DOUBLE_EQ(v->find("a")->array[1].number, -25.0);
  EXPECT_EQ(v->find("a")->array[4].textAt("b").value(), "x\"yA");
  EXPECT_FALSE(v->numberAt("c"));
}

TEST(GpsJson, RejectsGarbageWithoutThrowing) {
  for (const char* bad : {"", "{", "}", "{\"a\":}", "{\"a\":1,}", "[1 2]", "{\"a\":01}", "{'a':1}",
                          "{\"a\":1} trailing", "nan", "{\"a\":NaN}", "{\"a\":\"unterminated}", "\x01\x02",
                          "$GPGGA,120000.00,3334.8360000,N,10151.3180000,W,4,14,0.7,1000.0,M,-24,M,1.0,0001*FF"})
    EXPECT_FALSE(cg::parseJson(bad)) << bad;
  std::string deep(100, '[');
  deep += std::string(100, ']');
  EXPECT_FALSE(cg::parseJson(deep));  // nesting limit
}

TEST(GpsTime, ParsesIso8601Utc) {
  EXPECT_DOUBLE_EQ(cg::parseIsoTime("1970-01-01T00:00:10.500Z").value(), 10.5);
  EXPECT_DOUBLE_EQ(cg::parseIsoTime("2026-12-17T12:00:01.000Z").value(), 1797508801.0);
  EXPECT_FALSE(cg::parseIsoTime("2026-12-17 12:00:01"));
  EXPECT_FALSE(cg::parseIsoTime("2026-13-17T12:00:01Z"));
  EXPECT_FALSE(cg::parseIsoTime("2026-12-17T12:00:01Zjunk"));
}

TEST(GpsReports, RtkFixedIsGbasWithCappedDopSigma) {
  cg::GpsdReportConverter c(params());
  c.setConnected(true);
  const auto r = c.feed(kRtkTpv, 100.0);
  ASSERT_EQ(r.kind, cg::FeedResult::Kind::kFix);
  const cg::GpsFix& f = *r.fix;
  EXPECT_EQ(f.quality, cg::GpsQuality::kRtkFixed);
  EXPECT_EQ(cg::navSatStatus(f.quality), 2);  // NavSatStatus::STATUS_GBAS_FIX
  EXPECT_NEAR(f.latitude, 33.5806, 1e-9);
  EXPECT_NEAR(f.longitude, -101.855294608, 1e-9);
  EXPECT_DOUBLE_EQ(f.altitude, 976.0);  // ellipsoid height, not MSL
  EXPECT_DOUBLE_EQ(f.gps_time, 1797508801.0);
  EXPECT_EQ(f.sigma_source, "eph");
  // eph 13.3 m (DOP-based) is capped at rtk_fixed_max_sigma in RTK fixed.
  EXPECT_NEAR(std::sqrt(f.covariance[0]), 0.05, 1e-12);
  EXPECT_NEAR(std::sqrt(f.covariance[8]), 0.10, 1e-12);
  EXPECT_EQ(f.covariance_type, 1);
  EXPECT_EQ(c.health(100.5).level, 0);
}

TEST(GpsReports, GstGivesTheReceiversOwnSigmas) {
  cg::GpsdReportConverter c(params());
  EXPECT_EQ(c.feed(kGst, 100.0).kind, cg::FeedResult::Kind::kInfo);
  const auto f = c.feed(kRtkTpv, 100.9).fix;
  ASSERT_TRUE(f);
  EXPECT_EQ(f->sigma_source, "gst");
  EXPECT_NEAR(f->covariance[0], 0.015 * 0.015, 1e-12);  // east = lon sigma
  EXPECT_NEAR(f->covariance[4], 0.012 * 0.012, 1e-12);  // north = lat sigma
  EXPECT_NEAR(f->covariance[8], 0.024 * 0.024, 1e-12);
  EXPECT_EQ(f->covariance_type, 2);
  // An old GST is not used.
  EXPECT_EQ(c.feed(kRtkTpv, 103.0).fix->sigma_source, "eph");
}

TEST(GpsReports, FloatAndDgpsAreSbasSingleIsFix) {
  cg::GpsdReportConverter c(params());
  c.setConnected(true);
  const auto f = c.feed(kFloatTpv, 1.0).fix;
  ASSERT_TRUE(f);
  EXPECT_EQ(f->quality, cg::GpsQuality::kRtkFloat);
  EXPECT_EQ(cg::navSatStatus(f->quality), 1);
  EXPECT_NEAR(std::sqrt(f->covariance[0]), 0.5, 1e-12);
  const auto h = c.health(1.1);
  EXPECT_EQ(h.level, 1);
  EXPECT_NE(h.message.find("rtk_float"), std::string::npos);

  const auto d = c.feed(R"({"class":"TPV","status":2,"mode":2,"lat":1.0,"lon":2.0,"epx":3.92,"epy":1.96})", 2.0).fix;
  EXPECT_EQ(d->quality, cg::GpsQuality::kDgps);
  EXPECT_EQ(cg::navSatStatus(d->quality), 1);
  EXPECT_TRUE(std::isnan(d->altitude));  // 2-D fix
  EXPECT_EQ(d->sigma_source, "epx/epy");
  EXPECT_NEAR(std::sqrt(d->covariance[0]), 2.0, 1e-12);
  EXPECT_NEAR(std::sqrt(d->covariance[4]), 1.0, 1e-12);

  const auto s = c.feed(R"({"class":"TPV","mode":3,"lat":1.0,"lon":2.0,"alt":5.0})", 3.0).fix;
  EXPECT_EQ(s->quality, cg::GpsQuality::kSingle);  // no status field = plain GPS
  EXPECT_EQ(cg::navSatStatus(s->quality), 0);
  EXPECT_DOUBLE_EQ(s->altitude, 5.0);  // old gpsd: alt only
  EXPECT_EQ(s->sigma_source, "default");
  EXPECT_EQ(s->covariance_type, 0);
  EXPECT_NEAR(std::sqrt(s->covariance[0]), 10.0, 1e-12);
}

TEST(GpsReports, OutageIsNoFixThenStale) {
  cg::GpsdReportConverter c(params());
  c.setConnected(true);
  c.feed(kRtkTpv, 10.0);
  const auto f = c.feed(kNoFixTpv, 11.0).fix;
  ASSERT_TRUE(f);
  EXPECT_EQ(f->quality, cg::GpsQuality::kNone);
  EXPECT_EQ(cg::navSatStatus(f->quality), -1);
  EXPECT_TRUE(std::isnan(f->latitude));
  auto h = c.health(11.5);
  EXPECT_EQ(h.level, 2);
  EXPECT_NE(h.message.find("no fix"), std::string::npos);
  h = c.health(20.0);  // silence
  EXPECT_EQ(h.level, 2);
  EXPECT_NE(h.message.find("stale"), std::string::npos) << h.message;
  c.setConnected(false, "connection refused");
  EXPECT_NE(c.health(20.0).message.find("connection refused"), std::string::npos);
}

TEST(GpsReports, GarbageAndBadFixesAreRejectedNotPublished) {
  cg::GpsdReportConverter c(params());
  const char* bad[] = {
      "garbage", "{\"class\":\"TPV\"", "[1,2,3]", "{\"mode\":3}",
      R"({"class":"TPV","mode":3,"lat":"x","lon":2.0})",
      R"({"class":"TPV","mode":3,"lat":91.0,"lon":2.0})",
      R"({"class":"TPV","mode":3,"lat":1.0})",
      R"({"class":"TPV","mode":7,"lat":1.0,"lon":2.0})",
      R"({"class":"TPV","mode":2.5,"lat":1.0,"lon":2.0})",
      R"({"class":"TPV","mode":3,"lat":1e999,"lon":2.0})",
  };
  for (const char* line : bad) {
    const auto r = c.feed(line, 1.0);
    EXPECT_EQ(r.kind, cg::FeedResult::Kind::kRejected) << line;
    EXPECT_FALSE(r.fix) << line;
    EXPECT_FALSE(r.reason.empty());
  }
  EXPECT_EQ(c.rejected(), sizeof bad / sizeof bad[0]);
  EXPECT_EQ(c.fixes(), 0u);
  // Harmless reports are neither fixes nor rejections.
  EXPECT_EQ(c.feed(R"({"class":"VERSION","release":"3.22"})", 1.0).kind, cg::FeedResult::Kind::kIgnored);
  EXPECT_EQ(c.feed(R"({"class":"SKY","hdop":0.7,"satellites":[{"PRN":1,"used":true},{"PRN":2,"used":false}]})", 1.0).kind,
            cg::FeedResult::Kind::kInfo);
  c.setConnected(true);
  c.feed(kRtkTpv, 1.0);
  bool saw = false;
  for (const auto& [k, v] : c.health(1.0).values)
    if (k == "satellites used") saw = v == "1";
  EXPECT_TRUE(saw);
}

TEST(GpsReports, OtherDevicesAreIgnoredWhenOneIsWatched) {
  cg::GpsParams p = params();
  p.device = "/dev/ttyUSB0";
  cg::GpsdReportConverter c(p);
  EXPECT_EQ(c.feed(kRtkTpv, 1.0).kind, cg::FeedResult::Kind::kIgnored);
  p.device = "/dev/pts/3";
  cg::GpsdReportConverter d(p);
  EXPECT_EQ(d.feed(kRtkTpv, 1.0).kind, cg::FeedResult::Kind::kFix);
}

TEST(GpsParams, RangesAndCrossRules) {
  cg::GpsParams p;
  p.port = 0;
  p.rtk_float_max_sigma = 0.01;
  const auto e = p.validate();
  EXPECT_EQ(e.size(), 2u) << cotton_rover::common::joinErrors(e);
}

TEST(GpsdClient, WatchRequestNamesDeviceAndBaud) {
  EXPECT_EQ(cg::GpsdClient("localhost", 2947).watchRequest(), "?WATCH={\"enable\":true,\"json\":true};\n");
  const std::string w = cg::GpsdClient("localhost", 2947, "/dev/ttyUSB0", 115200).watchRequest();
  EXPECT_NE(w.find("\"device\":\"/dev/ttyUSB0\""), std::string::npos);
  EXPECT_NE(w.find("?DEVICE={\"path\":\"/dev/ttyUSB0\",\"bps\":115200};"), std::string::npos);
}

TEST(GpsdClient, UnreachableGpsdIsAnErrorNotACrash) {
  cg::GpsdClient c("127.0.0.1", 1);  // nothing listens on port 1
  std::string error;
  EXPECT_FALSE(c.connect(0.5, &error));
  EXPECT_FALSE(error.empty());
  std::vector<std::string> lines;
  EXPECT_FALSE(c.poll(lines, &error));
  cg::GpsdClient d("no-such-host.invalid", 2947);
  EXPECT_FALSE(d.connect(0.5, &error));
}
