// Tests for server/service/log.cc: every log line is valid UTF-8 whatever its fields hold.
#include "service/log.h"

#include <gtest/gtest.h>

namespace swarm::service {
namespace {

TEST(Log, TextKeepsUtf8AndEscapesEverythingElse) {
  EXPECT_EQ(log_text("job-000001 generation 3"), "job-000001 generation 3");
  EXPECT_EQ(log_text("Stra\xc3\x9f"
                     "e \xe2\x82\xac \xf0\x9f\xa4\x96"),
            "Stra\xc3\x9f"
            "e \xe2\x82\xac \xf0\x9f\xa4\x96");  // 2-, 3- and 4-byte forms kept
  EXPECT_EQ(log_text("a\xff"
                     "b"),
            "a\\xffb");                                                   // not UTF-8
  EXPECT_EQ(log_text("line\nbreak\x1b[31m"), "line\\x0abreak\\x1b[31m");  // no forged lines
  EXPECT_EQ(log_text("\xc0\xaf"), "\\xc0\\xaf");                          // an overlong '/'
  EXPECT_EQ(log_text("\xed\xa0\x80"), "\\xed\\xa0\\x80");                 // a surrogate
  EXPECT_EQ(log_text("\xe2\x82"), "\\xe2\\x82");                          // cut short
  EXPECT_EQ(log_text("back\\slash"), "back\\x5cslash");  // escapes stay unambiguous
}

}  // namespace
}  // namespace swarm::service
