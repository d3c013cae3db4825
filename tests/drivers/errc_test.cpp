// errc_test.cpp: GeoCOM return codes keep their numbers, names, severities and conditions.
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

// The table of docs/geocom.md ("Error conditions"), written out by hand: what a code means above
// the driver, compared the way the station and the api compare (ec == condition).
TEST(ReturnCodes, EachCodeMeansTheDocumentedCondition) {
  using c = drivers::instrument_condition;
  const std::pair<int, c> table[] = {{12, c::link_lost},
                                     {3075, c::link_lost},
                                     {3076, c::link_lost},
                                     {3095, c::link_lost},
                                     {3099, c::link_lost},
                                     {3103, c::link_lost},
                                     {3104, c::link_lost},
                                     {3105, c::link_lost},
                                     {3106, c::link_lost},
                                     {3108, c::link_lost},
                                     {3109, c::link_lost},
                                     {6, c::timeout},
                                     {3077, c::timeout},
                                     {13, c::busy},
                                     {512, c::busy},
                                     {538, c::busy},
                                     {786, c::busy},
                                     {1293, c::busy},
                                     {1793, c::busy},
                                     {513, c::no_target},
                                     {517, c::no_target},
                                     {1799, c::no_target},
                                     {8704, c::no_target},
                                     {8710, c::no_target},
                                     {8716, c::no_target},
                                     {8725, c::no_target},
                                     {514, c::several_targets},
                                     {8711, c::several_targets},
                                     {5, c::not_available},
                                     {27, c::not_available},
                                     {778, c::not_available},
                                     {790, c::not_available},
                                     {2308, c::not_available},
                                     {3081, c::not_available},
                                     {8714, c::not_available},
                                     {12544, c::not_available},
                                     {2, c::out_of_range},
                                     {22, c::out_of_range},
                                     {28, c::out_of_range},
                                     {267, c::out_of_range},
                                     {818, c::out_of_range},
                                     {8720, c::out_of_range},
                                     {1, c::instrument_fault},
                                     {14, c::instrument_fault},
                                     {1292, c::instrument_fault},
                                     {3080, c::instrument_fault},
                                     {99999, c::instrument_fault}};
  for (const auto& [rc, condition] : table) {
    const boost::system::error_code ec = make_rc_error(rc);
    EXPECT_EQ(ec, condition) << rc;
    EXPECT_TRUE(drivers::is_instrument_error(ec)) << rc;
    for (int other = 1; other <= static_cast<int>(drivers::instrument_condition_count); ++other) {
      if (other == static_cast<int>(condition)) continue;
      EXPECT_NE(ec, static_cast<c>(other)) << rc << " is also " << other;
    }
  }
  EXPECT_FALSE(drivers::is_instrument_error(make_rc_error(0)));
}

TEST(ClientCodes, EachCodeMeansTheDocumentedCondition) {
  using c = drivers::instrument_condition;
  const std::pair<client_errc, c> table[] = {{client_errc::timeout, c::timeout},
                                             {client_errc::link_down, c::link_lost},
                                             {client_errc::not_connected, c::link_lost},
                                             {client_errc::connect_failed, c::link_lost},
                                             {client_errc::busy, c::busy},
                                             {client_errc::unknown_rpc, c::not_available},
                                             {client_errc::vendor_failed, c::instrument_fault},
                                             {client_errc::malformed, c::instrument_fault},
                                             {client_errc::crc_mismatch, c::instrument_fault},
                                             {client_errc::line_too_long, c::instrument_fault},
                                             {client_errc::missing_params, c::instrument_fault}};
  for (const auto& [code, condition] : table) {
    const boost::system::error_code ec = code;
    EXPECT_EQ(ec, condition) << ec.message();
  }
  // What the station asks.
  EXPECT_TRUE(drivers::is_link_failure(client_errc::timeout));
  EXPECT_TRUE(drivers::is_link_failure(client_errc::link_down));
  EXPECT_FALSE(drivers::is_link_failure(make_rc_error(8710)));
  EXPECT_TRUE(drivers::is_lost_prism(make_rc_error(8711)));
  EXPECT_FALSE(drivers::is_lost_prism(make_rc_error(1293)));
  // Codes of other domains are not an instrument's.
  EXPECT_FALSE(drivers::is_instrument_error(make_error_code(boost::system::errc::io_error)));
  EXPECT_NE(make_error_code(boost::system::errc::timed_out),
            drivers::instrument_condition::timeout);
}

TEST(InstrumentConditions, HaveNamesAndMessages) {
  for (int v = 1; v <= static_cast<int>(drivers::instrument_condition_count); ++v) {
    const auto condition = static_cast<drivers::instrument_condition>(v);
    EXPECT_STRNE(drivers::to_string(condition), "") << v;
    const auto message = drivers::make_error_condition(condition).message();
    EXPECT_EQ(message.find("instrument condition"), std::string::npos) << v << ": " << message;
  }
  EXPECT_STREQ(drivers::to_string(drivers::instrument_condition::several_targets),
               "several_targets");
}

}  // namespace
}  // namespace gyrorts::geocom
