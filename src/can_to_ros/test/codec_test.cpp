// Hand-checked frames through the generated codecs: Motorola sawtooth start bits, signed
// fields, scale/offset, the Toyota checksum, Intel and 64-bit fields, multiplexing, length checks.
#include <gtest/gtest.h>

#include <cmath>

#include "can_to_ros/dbc/codec.h"
#include "can_to_ros/dbc/edge_cases.h"

using namespace can_to_ros;
using codec::DecodeStatus;

TEST(ToyotaChecksum, MatchesTheRuleByHand) {
  // SPEED 0xB4, 8 bytes: 8 + 0xB4 + 0x00 + sum(data[0..6]).
  const uint8_t d[8] = {0x00, 0x00, 0x00, 0x00, 0x12, 0x1C, 0xE8, 0x00};
  EXPECT_EQ(codec::toyotaChecksum(0xB4, d, 8), static_cast<uint8_t>((8 + 0xB4 + 0x12 + 0x1C + 0xE8) & 0xFF));
  // An id above 0xFF adds its high byte: 0x343 -> 0x43 + 0x03.
  const uint8_t z[8] = {};
  EXPECT_EQ(codec::toyotaChecksum(0x343, z, 8), (8 + 0x43 + 0x03) & 0xFF);
}

TEST(GeneratedCodec, SpeedMotorolaByHand) {
  // SPEED: SPEED 47|16@0+ (0.01) occupies bytes 5..6 big-endian; ENCODER 39|8 is byte 4.
  // 72.40 km/h = 7240 = 0x1C48.
  uint8_t d[8] = {0, 0, 0, 0, 0x05, 0x1C, 0x48, 0};
  d[7] = codec::toyotaChecksum(0xB4, d, 8);
  dbc::Speed s;
  ASSERT_EQ(dbc::Speed::decode(d, 8, &s), DecodeStatus::kOk);
  EXPECT_NEAR(s.speed, 72.40, 1e-9);
  EXPECT_EQ(s.encoder, 5u);
  d[7] ^= 1;  // one flipped checksum bit
  EXPECT_EQ(dbc::Speed::decode(d, 8, &s), DecodeStatus::kBadChecksum);
  EXPECT_EQ(dbc::Speed::decode(d, 7, &s), DecodeStatus::kBadLength);
}

TEST(GeneratedCodec, AccControlEncodeSignedWithChecksum) {
  dbc::AccControl a;
  a.accel_cmd = -1.234;  // m/s^2 -> raw -1234 = 0xFB2E, bytes 0..1
  a.permit_braking = true;
  a.release_standstill = true;
  a.acc_type = 1;
  uint8_t d[8];
  ASSERT_TRUE(a.encode(d));
  EXPECT_EQ(d[0], 0xFB);
  EXPECT_EQ(d[1], 0x2E);
  // byte 2: ACC_TYPE 23|2 -> bits 7..6 = 01; byte 3: bit 31 (RELEASE_STANDSTILL) and 30 (PERMIT_BRAKING)
  EXPECT_EQ(d[2], 0x40);
  EXPECT_EQ(d[3], 0xC0);
  EXPECT_EQ(d[7], codec::toyotaChecksum(0x343, d, 8));
  dbc::AccControl back;
  ASSERT_EQ(dbc::AccControl::decode(d, 8, &back), DecodeStatus::kOk);
  EXPECT_NEAR(back.accel_cmd, -1.234, 0.0005);
  EXPECT_TRUE(back.permit_braking);
  // Saturation is reported and the field holds its extreme, never a wrapped value.
  a.accel_cmd = 1e6;
  EXPECT_FALSE(a.encode(d));
  ASSERT_EQ(dbc::AccControl::decode(d, 8, &back), DecodeStatus::kOk);
  EXPECT_NEAR(back.accel_cmd, 32.767, 1e-9);
  a.accel_cmd = NAN;
  EXPECT_FALSE(a.encode(d));
  ASSERT_EQ(dbc::AccControl::decode(d, 8, &back), DecodeStatus::kOk);
  EXPECT_EQ(back.accel_cmd, 0.0);
}

TEST(GeneratedCodec, TrackASawtoothAndSigned) {
  // TRACK_A: LONG_DIST 15|13@0+ (0.04): bits 15..8 of byte 1 then 7..3 of byte 2.
  // LAT_DIST 31|11@0- (0.04): byte 3 + top 3 bits of byte 4. REL_SPEED 47|12@0- (0.025).
  dbc::TrackA3 t;
  t.long_dist = 81.92;   // raw 2048 = 0b1_0000_0000_000
  t.lat_dist = -1.0;     // raw -25 -> 11-bit 0x7E7
  t.rel_speed = -2.5;    // raw -100 -> 12-bit 0xF9C
  t.valid = true;
  t.counter = 7;
  uint8_t d[8];
  ASSERT_TRUE(t.encode(d));
  EXPECT_EQ(d[0], 7);
  EXPECT_EQ(d[1], 0x40);  // 2048 = 2^11 in 13 bits MSB-first from byte 1 bit 7: 0, 1, then 0s
  EXPECT_EQ(d[2] & 0xF8, 0x00);
  EXPECT_EQ(d[3], 0xFC);  // 0x7E7 << 5 = 0xFCE0
  EXPECT_EQ(d[4] & 0xE0, 0xE0);
  EXPECT_EQ(d[5], 0xF9);  // 0xF9C << 4 = 0xF9C0
  EXPECT_EQ(d[6] & 0xF0, 0xC0);
  EXPECT_EQ(d[6] & 0x01, 0x01);  // VALID 48|1: byte 6 bit 0
  dbc::TrackA3 back;
  ASSERT_EQ(dbc::TrackA3::decode(d, 8, &back), DecodeStatus::kOk);
  EXPECT_NEAR(back.long_dist, 81.92, 1e-9);
  EXPECT_NEAR(back.lat_dist, -1.0, 1e-9);
  EXPECT_NEAR(back.rel_speed, -2.5, 1e-9);
  EXPECT_TRUE(back.valid);
}

TEST(GeneratedCodec, IntelFieldsByHand) {
  edge_dbc::IntelMix m;
  const uint8_t ones[8] = {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF};
  ASSERT_EQ(edge_dbc::IntelMix::decode(ones, 8, &m), DecodeStatus::kOk);
  EXPECT_EQ(m.u3, 7u);
  EXPECT_DOUBLE_EQ(m.s13, -10.5);  // raw -1 * 0.5 - 10
  EXPECT_NEAR(m.u16_odd, 655.35, 1e-9);
  EXPECT_EQ(m.s31, 99);  // raw -1 + 100
  const uint8_t d[8] = {0x08, 0x00, 0x02, 0x00, 0x01, 0x00, 0x00, 0x00};
  ASSERT_EQ(edge_dbc::IntelMix::decode(d, 8, &m), DecodeStatus::kOk);
  EXPECT_EQ(m.u3, 0u);
  EXPECT_DOUBLE_EQ(m.s13, -9.5);                 // bit 3: raw 1
  EXPECT_NEAR(m.u16_odd, 327.68 + 0.01, 1e-9);   // bits 17 and 32: raw 0x8001
  uint8_t back[8];
  ASSERT_TRUE(m.encode(back));
  for (int i = 0; i < 8; ++i) EXPECT_EQ(back[i], d[i]) << i;
}

TEST(GeneratedCodec, SixtyFourBitFields) {
  const uint8_t d[8] = {0x01, 0, 0, 0, 0, 0, 0, 0x80};
  edge_dbc::IntelU64 u;
  ASSERT_EQ(edge_dbc::IntelU64::decode(d, 8, &u), DecodeStatus::kOk);
  EXPECT_EQ(u.all64, UINT64_C(0x8000000000000001));
  const uint8_t e[8] = {0x80, 0, 0, 0, 0, 0, 0, 0x01};
  edge_dbc::MotoS64 s;
  ASSERT_EQ(edge_dbc::MotoS64::decode(e, 8, &s), DecodeStatus::kOk);
  EXPECT_EQ(s.all64s, INT64_MIN + 1);
  uint8_t back[8];
  ASSERT_TRUE(s.encode(back));
  for (int i = 0; i < 8; ++i) EXPECT_EQ(back[i], e[i]) << i;
}

TEST(GeneratedCodec, MotorolaCrossingBytes) {
  uint8_t d[8] = {0x0A, 0xBC, 0xFF, 0xC0, 0, 0, 0, 0};  // BIT (30) set too
  d[7] = codec::toyotaChecksum(0x103, d, 8);
  edge_dbc::MotoSawtooth m;
  ASSERT_EQ(edge_dbc::MotoSawtooth::decode(d, 8, &m), DecodeStatus::kOk);
  EXPECT_EQ(m.cross, 0xABCu);          // 3|12@0+: low nibble of byte 0, then byte 1
  EXPECT_DOUBLE_EQ(m.neg, 0.75);       // 23|9@0-: raw 0x1FF = -1 -> -0.25 + 1
  EXPECT_TRUE(m.bit);
  EXPECT_DOUBLE_EQ(m.long_, 0.0);
}

TEST(GeneratedCodec, MultiplexedPresence) {
  const uint8_t d[8] = {0x40, 0x11, 0x03, 0x00, 0, 0, 0, 0};  // MUX 1, COMMON 0x11, A1 raw 3
  const codec::MessageInfo* info = edge_dbc::findMessage(0x104, false);
  ASSERT_NE(info, nullptr);
  codec::SignalValue v[5];
  ASSERT_EQ(info->decode(d, 8, v), DecodeStatus::kOk);
  EXPECT_TRUE(v[0].present);
  EXPECT_EQ(v[0].ivalue, 1);
  EXPECT_EQ(v[1].ivalue, 0x11);
  EXPECT_FALSE(v[2].present);  // A0: MUX 0 only
  EXPECT_TRUE(v[3].present);
  EXPECT_EQ(v[3].ivalue, 11);  // 3 * 2 + 5
  EXPECT_FALSE(v[4].present);
}

TEST(GeneratedCodec, ShortFrameAndLength) {
  const uint8_t d[3] = {0x9F, 0xFF, 0x2A};
  edge_dbc::Short3 m;
  ASSERT_EQ(edge_dbc::Short3::decode(d, 3, &m), DecodeStatus::kOk);
  EXPECT_EQ(m.hi, 9u);
  EXPECT_EQ(m.mid, -6);  // raw 0xFFF = -1, offset -5
  EXPECT_EQ(m.low, 42u);
  EXPECT_EQ(edge_dbc::Short3::decode(d, 2, &m), DecodeStatus::kBadLength);
}

TEST(GeneratedCodec, DispatchNeverVisitsBadFrames) {
  uint8_t d[8] = {0, 0, 0, 0, 0, 0x1C, 0x48, 0};
  int visits = 0;
  auto count = [&](const auto&) { ++visits; };
  EXPECT_EQ(dbc::dispatch(0xB4, false, d, 8, count), DecodeStatus::kBadChecksum);
  EXPECT_EQ(dbc::dispatch(0x7FF, false, d, 8, count), DecodeStatus::kUnknownId);
  EXPECT_EQ(dbc::dispatch(0xB4, true, d, 8, count), DecodeStatus::kUnknownId);
  EXPECT_EQ(visits, 0);
  d[7] = codec::toyotaChecksum(0xB4, d, 8);
  EXPECT_EQ(dbc::dispatch(0xB4, false, d, 8, count), DecodeStatus::kOk);
  EXPECT_EQ(visits, 1);
}

TEST(GeneratedCodec, TopicMapComesFromTheYaml) {
  EXPECT_EQ(dbc::topics::publishedOn(dbc::Speed::kId), dbc::topics::kVehicleState);
  EXPECT_EQ(dbc::topics::publishedOn(dbc::TrackB15::kId), dbc::topics::kRadarTracks);
  EXPECT_EQ(dbc::topics::feeds(dbc::TrackA7::kId), dbc::topics::kRadarTracks);
  EXPECT_EQ(dbc::topics::feeds(dbc::PcmCruise::kId), dbc::topics::kVehicleState | dbc::topics::kCruise);
  EXPECT_EQ(dbc::topics::publishedOn(0x7FF), 0u);
}

#include "can_to_ros/core/encode.h"

TEST(EncodeFrame, AccControlReadyToSend) {
  dbc::AccControl a;
  a.accel_cmd = 0.5;
  Frame f;
  ASSERT_TRUE(encodeFrame(a, 12.5, 0, &f));
  EXPECT_EQ(f.id, 0x343u);
  EXPECT_EQ(f.dlc, 8);
  EXPECT_FALSE(f.is_extended);
  EXPECT_DOUBLE_EQ(f.stamp_s, 12.5);
  EXPECT_EQ(f.data[0], 0x01);  // 500 = 0x01F4
  EXPECT_EQ(f.data[1], 0xF4);
  EXPECT_EQ(f.data[7], codec::toyotaChecksum(0x343, f.data.data(), 8));
  int visits = 0;
  EXPECT_EQ(dbc::dispatch(f.id, f.is_extended, f.data.data(), f.dlc, [&](const auto&) { ++visits; }),
            DecodeStatus::kOk);
  EXPECT_EQ(visits, 1);
}
