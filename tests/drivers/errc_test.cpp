// errc_test.cpp: GeoCOM return codes keep their numbers, names and severities.
#include "drivers/geocom/errc.hpp"

#include <gtest/gtest.h>

namespace gyrorts::geocom {
namespace {

TEST(ReturnCodes, KeepGeoComNumbers) {
  EXPECT_EQ(static_cast<int>(errc::aut_no_target), 8710);
  const boost::system::error_code ec = errc::aut_no_target;
  EXPECT_EQ(ec.value(), 8710);
  EXPECT_EQ(&ec.category(), &rc_category());
  EXPECT_EQ(ec, make_rc_error(8710));
  EXPECT_NE(ec.message().find("GRC_AUT_NO_TARGET"), std::string::npos);
}

TEST(ReturnCodes, NamesOfTheIssueList) {
  const std::pair<int, const char*> named[] = {
      {0, "GRC_OK"},
      {1283, "GRC_TMC_NO_FULL_CORRECTION"},
      {1284, "GRC_TMC_ACCURACY_GUARANTEE"},
      {1285, "GRC_TMC_ANGLE_OK"},
      {1292, "GRC_TMC_DIST_ERROR"},
      {1293, "GRC_TMC_BUSY"},
      {3077, "GRC_COM_TIMEDOUT"},
      {3080, "GRC_COM_CANT_DECODE_REQ"},
      {3081, "GRC_COM_PROC_UNAVAIL"},
      {8704, "GRC_AUT_TIMEOUT"},
      {8710, "GRC_AUT_NO_TARGET"},
      {8711, "GRC_AUT_MULTIPLE_TARGETS"},
      {8716, "GRC_AUT_ACCURACY"},
      {8725, "GRC_AUT_NO_LOCK"},
  };
  for (const auto& [code, name] : named) {
    EXPECT_EQ(rc_name(code), name) << code;
    EXPECT_TRUE(rc_known(code)) << code;
  }
  EXPECT_EQ(rc_name(4242), "GRC_UNKNOWN");
  EXPECT_FALSE(rc_known(4242));
  EXPECT_EQ(make_rc_error(4242).message(), "GeoCOM return code 4242");
}

TEST(ReturnCodes, Severities) {
  EXPECT_EQ(rc_severity(0), severity::ok);
  for (int warn : {1283, 1284, 1285, 1288, 1289}) EXPECT_EQ(rc_severity(warn), severity::warning);
  for (int err : {1, 2, 1290, 1292, 1293, 3077, 3080, 3081, 8704, 8710, 8711, 8725, 4242}) {
    EXPECT_EQ(rc_severity(err), severity::error) << err;
  }
}

TEST(ReturnCodes, AnglesOnlyWarnings) {
  for (int rc : {1285, 1288, 1289}) {
    EXPECT_TRUE(rc_angles_only(rc)) << rc;
    EXPECT_EQ(rc_severity(rc), severity::warning) << rc;
  }
  for (int rc : {0, 1283, 1284, 1292}) EXPECT_FALSE(rc_angles_only(rc)) << rc;
}

TEST(ClientCodes, HaveTheirOwnCategory) {
  const boost::system::error_code ec = client_errc::timeout;
  EXPECT_EQ(&ec.category(), &client_category());
  EXPECT_NE(ec, make_rc_error(static_cast<int>(client_errc::timeout)));
  EXPECT_FALSE(ec.message().empty());
}

}  // namespace
}  // namespace gyrorts::geocom
