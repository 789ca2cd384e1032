#include "gates.h"

#include <gtest/gtest.h>

#include "util/error.h"

using namespace vkvr::harness;

namespace {
nlohmann::json result() {
  nlohmann::json j;
  j["nonbackground_pixels"] = 100;
  for (const char* ch : {"R", "G", "B", "combined"}) {
    j["channels"][ch]["structured"]["M_struc"] = std::string(ch) == "G" ? 60.0 : 10.0;
    j["channels"][ch]["noise"]["snr"] = nullptr;  // infinite SNR
  }
  return j;
}
}  // namespace

TEST(Gates, Parse) {
  const Gate g = parseGate("structured.M_struc=50");
  EXPECT_EQ("structured.M_struc", g.key);
  EXPECT_EQ(50.0, g.limit);
  EXPECT_EQ(1e-3, parseGate("a.b=1e-3").limit);
  for (const char* bad : {"structured.M_struc", "=5", "x=", "x=abc", "x=5y"})
    EXPECT_THROW(parseGate(bad), vkvr::InputError) << bad;
}

TEST(Gates, ChannelKeysApplyToEveryChannel) {
  const auto r = evaluateGates(result(), {parseGate("structured.M_struc=50")});
  ASSERT_EQ(4u, r.size());
  int exceeded = 0;
  for (const GateResult& g : r) {
    exceeded += g.exceeded;
    if (g.exceeded) {
      EXPECT_EQ("channels.G.structured.M_struc", g.path);
    }
  }
  EXPECT_EQ(1, exceeded);
  const auto ok = evaluateGates(result(), {parseGate("structured.M_struc=60")});  // ≤ holds
  for (const GateResult& g : ok) EXPECT_FALSE(g.exceeded);
}

TEST(Gates, TopLevelAndExplicitPaths) {
  auto r = evaluateGates(result(), {parseGate("nonbackground_pixels=99")});
  ASSERT_EQ(1u, r.size());
  EXPECT_TRUE(r[0].exceeded);
  r = evaluateGates(result(), {parseGate("channels.R.structured.M_struc=20")});
  ASSERT_EQ(1u, r.size());
  EXPECT_FALSE(r[0].exceeded);
  // A null (infinite SNR) never exceeds.
  for (const GateResult& g : evaluateGates(result(), {parseGate("noise.snr=1")})) EXPECT_FALSE(g.exceeded);
}

TEST(Gates, UnknownKeyIsAnInputError) {
  EXPECT_THROW(evaluateGates(result(), {parseGate("structured.nothing=1")}), vkvr::InputError);
  EXPECT_THROW(evaluateGates(result(), {parseGate("channels=1")}), vkvr::InputError);  // not a number
}
