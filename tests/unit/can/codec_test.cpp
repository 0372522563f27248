// CANopen and packed-frame codecs against byte vectors written out by hand
// from CiA 301/402, and the decoders' refusal of wrong ids and lengths.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "skillsynth/can/cia301.hpp"
#include "skillsynth/can/packed_frames.hpp"
#include "skillsynth/can/pdo_codec.hpp"

namespace skillsynth::can {
namespace {

std::vector<std::uint8_t> bytes(const CanFrame& f) {
  return {f.data.begin(), f.data.begin() + f.len};
}

TEST(Cia301Codec, NmtAndSyncAndHeartbeatBytes) {
  const CanFrame nmt = cia301::makeNmt(cia301::NmtCommand::kResetNode, 5);
  EXPECT_EQ(nmt.id, 0x000U);
  EXPECT_EQ(bytes(nmt), (std::vector<std::uint8_t>{0x81, 0x05}));
  const auto back = cia301::decodeNmt(nmt);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->command, cia301::NmtCommand::kResetNode);
  EXPECT_EQ(back->node, 5);

  EXPECT_EQ(cia301::makeSync().id, 0x080U);
  EXPECT_EQ(cia301::makeSync().len, 0);
  EXPECT_TRUE(cia301::isSync(cia301::makeSync()));

  const CanFrame hb = cia301::makeHeartbeat(3, cia301::NmtState::kOperational);
  EXPECT_EQ(hb.id, 0x703U);
  EXPECT_EQ(bytes(hb), (std::vector<std::uint8_t>{0x05}));
  const auto h = cia301::decodeHeartbeat(hb);
  ASSERT_TRUE(h);
  EXPECT_EQ(h->node, 3);
  EXPECT_EQ(h->state, cia301::NmtState::kOperational);
}

TEST(Cia301Codec, HeartbeatRefusesWrongLengthIdAndState) {
  CanFrame hb = cia301::makeHeartbeat(3, cia301::NmtState::kOperational);
  hb.len = 2;
  EXPECT_FALSE(cia301::decodeHeartbeat(hb));
  hb = cia301::makeHeartbeat(3, cia301::NmtState::kOperational);
  hb.data[0] = 0x06;  // not a heartbeat state
  EXPECT_FALSE(cia301::decodeHeartbeat(hb));
  hb = cia301::makeHeartbeat(3, cia301::NmtState::kOperational);
  hb.id = 0x700;  // node 0 does not exist
  EXPECT_FALSE(cia301::decodeHeartbeat(hb));
  hb.id = 0x703;
  hb.flags = kFlagExtended;
  EXPECT_FALSE(cia301::decodeHeartbeat(hb));
}

TEST(Cia301Codec, EmergencyBytes) {
  cia301::Emergency e;
  e.node = 4;
  e.error_code = 0x8130;
  e.error_register = 0x11;
  e.manufacturer[0] = 0xAA;
  const CanFrame f = cia301::makeEmergency(e);
  EXPECT_EQ(f.id, 0x084U);
  EXPECT_EQ(bytes(f), (std::vector<std::uint8_t>{0x30, 0x81, 0x11, 0xAA, 0, 0, 0, 0}));
  const auto back = cia301::decodeEmergency(f);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->node, 4);
  EXPECT_EQ(back->error_code, 0x8130);
  EXPECT_EQ(back->error_register, 0x11);
  CanFrame short_frame = f;
  short_frame.len = 7;
  EXPECT_FALSE(cia301::decodeEmergency(short_frame));
  // SYNC shares 0x080 with the EMCY base: it must not decode as an EMCY.
  EXPECT_FALSE(cia301::decodeEmergency(cia301::makeSync()));
}

TEST(Cia301Codec, SdoExpeditedDownloadBytes) {
  // 1016h:01 = 0x007F0032 (consumer heartbeat of node 127, 50 ms) to node 2:
  // 23 16 10 01 32 00 7F 00 (ccs 1, n 0, e 1, s 1).
  const CanFrame f = cia301::makeSdoDownload(2, {0x1016, 1}, 0x007F0032, 4);
  EXPECT_EQ(f.id, 0x602U);
  EXPECT_EQ(bytes(f), (std::vector<std::uint8_t>{0x23, 0x16, 0x10, 0x01, 0x32, 0x00, 0x7F, 0x00}));
  // 6060h:00 = 10 (one byte): 2F 60 60 00 0A 00 00 00.
  const CanFrame m = cia301::makeSdoDownload(2, {0x6060, 0}, 10, 1);
  EXPECT_EQ(bytes(m), (std::vector<std::uint8_t>{0x2F, 0x60, 0x60, 0x00, 0x0A, 0, 0, 0}));
  // 1017h:00 = 100 ms (two bytes): 2B 17 10 00 64 00 00 00.
  const CanFrame h = cia301::makeSdoDownload(2, {0x1017, 0}, 100, 2);
  EXPECT_EQ(bytes(h), (std::vector<std::uint8_t>{0x2B, 0x17, 0x10, 0x00, 0x64, 0, 0, 0}));

  const auto req = cia301::decodeSdoRequest(f);
  ASSERT_TRUE(req);
  EXPECT_EQ(req->kind, cia301::SdoKind::kDownload);
  EXPECT_EQ(req->at, (cia301::SdoAddress{0x1016, 1}));
  EXPECT_EQ(req->value, 0x007F0032U);
  EXPECT_EQ(req->size, 4);
  const auto one = cia301::decodeSdoRequest(m);
  ASSERT_TRUE(one);
  EXPECT_EQ(one->size, 1);
  EXPECT_EQ(one->value, 10U);
}

TEST(Cia301Codec, SdoResponsesAndAbort) {
  const CanFrame ack = cia301::makeSdoDownloadAck(2, {0x1016, 1});
  EXPECT_EQ(ack.id, 0x582U);
  EXPECT_EQ(bytes(ack), (std::vector<std::uint8_t>{0x60, 0x16, 0x10, 0x01, 0, 0, 0, 0}));
  const auto a = cia301::decodeSdoResponse(ack);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->kind, cia301::SdoKind::kDownload);

  // Upload of 6041h (2 bytes) = 0x0237: 4B 41 60 00 37 02 00 00.
  const CanFrame up = cia301::makeSdoUploadReply(2, {0x6041, 0}, 0x0237, 2);
  EXPECT_EQ(bytes(up), (std::vector<std::uint8_t>{0x4B, 0x41, 0x60, 0x00, 0x37, 0x02, 0, 0}));
  const auto u = cia301::decodeSdoResponse(up);
  ASSERT_TRUE(u);
  EXPECT_EQ(u->kind, cia301::SdoKind::kUpload);
  EXPECT_EQ(u->value, 0x0237U);
  EXPECT_EQ(u->size, 2);

  // Abort 06020000h: 80 00 20 00 00 00 02 06.
  const CanFrame ab =
      cia301::makeSdoAbort(cia301::kSdoResponseBase, 2, {0x2000, 0}, cia301::kAbortNoObject);
  EXPECT_EQ(bytes(ab), (std::vector<std::uint8_t>{0x80, 0x00, 0x20, 0x00, 0x00, 0x00, 0x02, 0x06}));
  const auto x = cia301::decodeSdoResponse(ab);
  ASSERT_TRUE(x);
  EXPECT_EQ(x->kind, cia301::SdoKind::kAbort);
  EXPECT_EQ(x->value, cia301::kAbortNoObject);

  CanFrame bad = ack;
  bad.len = 4;
  EXPECT_FALSE(cia301::decodeSdoResponse(bad));
  bad = ack;
  bad.data[0] = 0x00;  // segmented download response: not expedited
  EXPECT_FALSE(cia301::decodeSdoResponse(bad));
  // A request is not a response (0x600 vs 0x580).
  EXPECT_FALSE(cia301::decodeSdoResponse(cia301::makeSdoUpload(2, {0x6041, 0})));
}

TEST(PdoCodec, RxPdo1TorqueBytesAndSaturation) {
  const CanFrame f = encodeRxPdo1(3, DriveMode::kCyclicSyncTorque, RxPdo1{0x000F, -500});
  EXPECT_EQ(f.id, 0x203U);
  // controlword 0x000F, target -500 = 0xFE0C.
  EXPECT_EQ(bytes(f), (std::vector<std::uint8_t>{0x0F, 0x00, 0x0C, 0xFE}));
  const auto back = decodeRxPdo1(f, 3, DriveMode::kCyclicSyncTorque);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->controlword, 0x000F);
  EXPECT_EQ(back->target, -500);
  const CanFrame sat = encodeRxPdo1(3, DriveMode::kCyclicSyncTorque, RxPdo1{0x000F, 40000});
  EXPECT_EQ(decodeRxPdo1(sat, 3, DriveMode::kCyclicSyncTorque)->target, 32767);
  EXPECT_FALSE(decodeRxPdo1(f, 4, DriveMode::kCyclicSyncTorque));
  EXPECT_FALSE(decodeRxPdo1(f, 3, DriveMode::kCyclicSyncPosition));  // 6 bytes expected
  const CanFrame csp = encodeRxPdo1(3, DriveMode::kCyclicSyncPosition, RxPdo1{0x000F, -2});
  EXPECT_EQ(bytes(csp), (std::vector<std::uint8_t>{0x0F, 0x00, 0xFE, 0xFF, 0xFF, 0xFF}));
}

TEST(PdoCodec, TxPdo1Bytes) {
  const TxPdo1 pdo{0x0237, -123456, -250};
  const CanFrame f = encodeTxPdo1(6, pdo);
  EXPECT_EQ(f.id, 0x186U);
  // -123456 = 0xFFFE1DC0, -250 = 0xFF06.
  EXPECT_EQ(bytes(f), (std::vector<std::uint8_t>{0x37, 0x02, 0xC0, 0x1D, 0xFE, 0xFF, 0x06, 0xFF}));
  const auto back = decodeTxPdo1(f);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->statusword, 0x0237);
  EXPECT_EQ(back->position_counts, -123456);
  EXPECT_EQ(back->current_per_mille, -250);
  EXPECT_EQ(txPdo1Node(f), 6);
  CanFrame bad = f;
  bad.len = 7;
  EXPECT_FALSE(decodeTxPdo1(bad));
  bad = f;
  bad.id = 0x180;
  EXPECT_FALSE(decodeTxPdo1(bad));
  bad = f;
  bad.flags = kFlagRemote;
  EXPECT_FALSE(decodeTxPdo1(bad));
}

TEST(PackedFrames, FourJointsLittleEndian) {
  const PackedValues v{1, -1, 0x1234, -32768};
  const CanFrame f = encodePacked(0x211, v);
  EXPECT_EQ(f.id, 0x211U);
  EXPECT_EQ(bytes(f), (std::vector<std::uint8_t>{0x01, 0x00, 0xFF, 0xFF, 0x34, 0x12, 0x00, 0x80}));
  const auto back = decodePacked(f, 0x211);
  ASSERT_TRUE(back);
  EXPECT_EQ(*back, v);
  EXPECT_EQ(packedFrameIndex(f, 0x210, 4), 1U);
  EXPECT_FALSE(packedFrameIndex(f, 0x210, 1));
  EXPECT_FALSE(decodePacked(f, 0x210));
  CanFrame bad = f;
  bad.len = 6;
  EXPECT_FALSE(decodePacked(bad, 0x211));
  EXPECT_FALSE(packedFrameIndex(bad, 0x210, 4));
}

TEST(PackedFrames, ScaleRoundsAndSaturates) {
  EXPECT_EQ(toPackedLsb(1.0, 0.001), 1000);
  EXPECT_EQ(toPackedLsb(-0.0015, 0.001), -2);  // round half away from zero
  EXPECT_EQ(toPackedLsb(100.0, 0.001), 32767);
  EXPECT_EQ(toPackedLsb(-100.0, 0.001), -32768);
  EXPECT_EQ(toPackedLsb(std::nan(""), 0.001), 0);
  EXPECT_DOUBLE_EQ(fromPackedLsb(-2, 0.5), -1.0);
}

}  // namespace
}  // namespace skillsynth::can
