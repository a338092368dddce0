// The host StreamDecoder: chunking, resynchronisation, counters, sequence gaps, and a long
// seeded corruption run in which no corrupted frame may be accepted.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "test_frames.h"
#include "wmr/serial/codec.h"
#include "wmr/serial/stream_decoder.h"

namespace wmr::serial::test {
namespace {

struct Sent {
  std::vector<Message> messages;
  Bytes stream;
};

Sent RandomTraffic(std::mt19937_64& rng, int n) {
  Sent s;
  std::uniform_int_distribution<int> pick(0, static_cast<int>(std::size(kAllIds)) - 1);
  for (int i = 0; i < n; ++i) {
    // Hello/HelloAck reset the sequence baseline; keep them out of gap-counting streams.
    std::uint8_t id;
    do {
      id = kAllIds[pick(rng)];
    } while (id == WMR_MSG_HELLO || id == WMR_MSG_HELLO_ACK);
    const wmr_msg w = RandomWire(rng, id, static_cast<std::uint8_t>(i));
    s.messages.push_back(FromWire(w));
    const Bytes b = EncodeWire(w);
    s.stream.insert(s.stream.end(), b.begin(), b.end());
  }
  return s;
}

TEST(StreamDecoder, ChunkingDoesNotMatter) {
  std::mt19937_64 rng(21);
  const Sent sent = RandomTraffic(rng, 500);
  StreamDecoder whole;
  EXPECT_EQ(whole.Push(sent.stream), sent.messages);
  StreamDecoder chunked;
  std::vector<Message> got;
  std::uniform_int_distribution<std::size_t> len(0, 40);
  for (std::size_t pos = 0; pos < sent.stream.size();) {
    const std::size_t n = std::min(len(rng), sent.stream.size() - pos);
    chunked.Push(std::span(sent.stream).subspan(pos, n), got);
    pos += n;
  }
  EXPECT_EQ(got, sent.messages);
  EXPECT_EQ(chunked.counters().frames_ok, 500u);
  EXPECT_EQ(chunked.counters().rejected_frames(), 0u);
  EXPECT_EQ(chunked.counters().garbage_bytes, 0u);
  EXPECT_EQ(chunked.counters().sequence_gaps, 0u);
}

TEST(StreamDecoder, ResynchronisesAfterRandomGarbage) {
  // Garbage (zeros included) between frames never costs the following frame, because every
  // frame starts with its own delimiter.
  std::mt19937_64 rng(22);
  const Sent sent = RandomTraffic(rng, 2000);
  Bytes stream;
  std::uint64_t garbage = 0;
  std::uniform_int_distribution<int> glen(0, 80);
  std::uniform_int_distribution<int> gbyte(0, 255);
  std::size_t pos = 0;
  for (std::size_t i = 0; i < sent.messages.size(); ++i) {
    const int n = glen(rng);
    for (int k = 0; k < n; ++k) stream.push_back(static_cast<std::uint8_t>(gbyte(rng)));
    garbage += static_cast<std::uint64_t>(n);
    // Copy frame i (it runs from its leading to its trailing delimiter).
    const std::size_t end =
        std::find(sent.stream.begin() + pos + 1, sent.stream.end(), 0) - sent.stream.begin() + 1;
    stream.insert(stream.end(), sent.stream.begin() + pos, sent.stream.begin() + end);
    pos = end;
  }
  StreamDecoder d;
  EXPECT_EQ(d.Push(stream), sent.messages);
  const DecoderCounters& c = d.counters();
  EXPECT_EQ(c.frames_ok, sent.messages.size());
  EXPECT_GT(c.rejected_frames(), 500u);
  EXPECT_GT(c.resyncs, 10u);  // runs of > 24 non-zero bytes
  EXPECT_GT(c.garbage_bytes, garbage / 2);
  EXPECT_LE(c.garbage_bytes, garbage);  // zeros in the garbage are delimiters, not garbage
  EXPECT_EQ(c.sequence_gaps, 0u);
}

TEST(StreamDecoder, CountsSequenceGaps) {
  std::mt19937_64 rng(23);
  Bytes stream;
  for (int seq : {0, 1, 2, 4, 5, 9, 10}) {  // 3 missing, then 6..8 missing
    const Bytes b = EncodeWire(RandomWire(rng, WMR_MSG_HEARTBEAT, static_cast<std::uint8_t>(seq)));
    stream.insert(stream.end(), b.begin(), b.end());
  }
  StreamDecoder d;
  EXPECT_EQ(d.Push(stream).size(), 7u);
  EXPECT_EQ(d.counters().sequence_gaps, 2u);
  EXPECT_EQ(d.counters().frames_missed, 4u);
}

TEST(StreamDecoder, SequenceWrapsAndHelloRestartsIt) {
  std::mt19937_64 rng(24);
  Bytes stream;
  auto add = [&](std::uint8_t id, int seq) {
    const Bytes b = EncodeWire(RandomWire(rng, id, static_cast<std::uint8_t>(seq)));
    stream.insert(stream.end(), b.begin(), b.end());
  };
  add(WMR_MSG_HEARTBEAT, 254);
  add(WMR_MSG_HEARTBEAT, 255);
  add(WMR_MSG_HEARTBEAT, 0);  // wrap: no gap
  add(WMR_MSG_HELLO_ACK, 0);  // the peer restarted its counter: no gap
  add(WMR_MSG_HEARTBEAT, 1);
  StreamDecoder d;
  d.Push(stream);
  EXPECT_EQ(d.counters().frames_ok, 5u);
  EXPECT_EQ(d.counters().sequence_gaps, 0u);
}

TEST(StreamDecoder, ForeignVersionIsCountedAndReported) {
  StreamDecoder d;
  EXPECT_TRUE(d.Push(RawFrame(3, WMR_MSG_HELLO_ACK, 0, 8, Bytes(8, 1))).empty());
  EXPECT_EQ(d.counters().version_errors, 1u);
  EXPECT_EQ(d.counters().last_foreign_version, 3);
  EXPECT_TRUE(d.Push(RawFrame(1, 0x55, 0, 2, {1, 2})).empty());
  EXPECT_EQ(d.counters().unknown_id_errors, 1u);
}

TEST(StreamDecoder, GarbageBytesAreCountedExactly) {
  std::mt19937_64 rng(25);
  const Bytes good = EncodeWire(RandomWire(rng, WMR_MSG_HEARTBEAT, 0));
  Bytes stream = {0x00, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x00};  // 7-byte junk frame
  stream.insert(stream.end(), good.begin(), good.end());
  stream.insert(stream.end(), 30, 0x5A);  // over-long: 25 bytes until detected, 5 discarded
  stream.insert(stream.end(), good.begin(), good.end());
  StreamDecoder d;
  EXPECT_EQ(d.Push(stream).size(), 2u);
  EXPECT_EQ(d.counters().garbage_bytes, 37u);
  EXPECT_EQ(d.counters().rejected_frames(), 2u);
  EXPECT_EQ(d.counters().overlong_errors, 1u);
  EXPECT_EQ(d.counters().resyncs, 1u);
  EXPECT_EQ(d.counters().bytes, stream.size());
  // The wrapped board receiver saw the same.
  EXPECT_EQ(d.link_counters().frames_ok, 2);
  EXPECT_EQ(d.link_counters().overlong_errors, 1);
}

TEST(StreamDecoder, ResetForgetsEverything) {
  std::mt19937_64 rng(26);
  const Bytes good = EncodeWire(RandomWire(rng, WMR_MSG_HEARTBEAT, 0));
  StreamDecoder d;
  d.Push(std::span(good).first(good.size() / 2));  // half a frame
  d.Reset();
  EXPECT_EQ(d.counters().bytes, 0u);
  EXPECT_EQ(d.Push(good).size(), 1u);
  EXPECT_EQ(d.counters().rejected_frames(), 0u);
}

// ---- The long corruption run ----------------------------------------------------------

struct Channel {
  double bit_error_rate;
  double drop_rate;    // per byte
  double insert_rate;  // per byte: a random byte is inserted before it
};

// Applies the channel. Geometric gaps between events keep it O(events), not O(bits).
Bytes Corrupt(const Bytes& in, const Channel& ch, std::mt19937_64& rng) {
  std::geometric_distribution<std::uint64_t> next_flip(ch.bit_error_rate);
  std::geometric_distribution<std::uint64_t> next_drop(ch.drop_rate);
  std::geometric_distribution<std::uint64_t> next_insert(ch.insert_rate);
  std::uniform_int_distribution<int> any_byte(0, 255);
  Bytes out = in;
  for (std::uint64_t bit = next_flip(rng); bit < out.size() * 8; bit += 1 + next_flip(rng)) {
    out[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
  }
  Bytes result;
  result.reserve(out.size() + out.size() / 100);
  std::uint64_t drop_at = next_drop(rng);
  std::uint64_t insert_at = next_insert(rng);
  for (std::uint64_t i = 0; i < out.size(); ++i) {
    if (i == insert_at) {
      result.push_back(static_cast<std::uint8_t>(any_byte(rng)));
      insert_at += 1 + next_insert(rng);
    }
    if (i == drop_at) {
      drop_at += 1 + next_drop(rng);
      continue;
    }
    result.push_back(out[i]);
  }
  return result;
}

TEST(StreamDecoderCorruption, NoCorruptedFrameIsEverAccepted) {
  // 200k frames in four channel conditions, 50k frames each.
  const Channel channels[] = {
      {1e-5, 1e-5, 1e-5},
      {1e-4, 1e-5, 1e-5},
      {3e-4, 1e-4, 1e-4},
      {1e-3, 1e-4, 1e-4},
  };
  std::mt19937_64 rng(20261214);
  std::uint64_t total_sent = 0, total_ok = 0, total_rejected = 0, false_accepts = 0;
  for (const Channel& ch : channels) {
    const Sent sent = RandomTraffic(rng, 50'000);
    const Bytes received = Corrupt(sent.stream, ch, rng);
    StreamDecoder d;
    std::vector<Message> got;
    got.reserve(sent.messages.size());
    std::uniform_int_distribution<std::size_t> chunk(1, 64);
    for (std::size_t pos = 0; pos < received.size();) {
      const std::size_t n = std::min(chunk(rng), received.size() - pos);
      d.Push(std::span(received).subspan(pos, n), got);
      pos += n;
    }
    // Every accepted message must be the next sent one or a later one, in order. A search
    // window of 300 frames is far beyond any loss burst at these rates (and beyond seq wrap,
    // so a mismatched message cannot hide behind an equal one by chance).
    std::size_t next = 0, first = 0, last = 0;
    for (std::size_t k = 0; k < got.size(); ++k) {
      std::size_t j = next;
      while (j < sent.messages.size() && j < next + 300 && !(sent.messages[j] == got[k])) ++j;
      if (j >= sent.messages.size() || j >= next + 300) {
        ++false_accepts;
        ADD_FAILURE() << "accepted a message that was never sent, near frame " << next;
        continue;
      }
      if (k == 0) first = j;
      last = j;
      next = j + 1;
    }
    const DecoderCounters& c = d.counters();
    EXPECT_EQ(c.frames_ok, got.size());
    // Sequence accounting closes: every frame between the first and last accepted one was
    // either accepted or counted missing.
    EXPECT_EQ(c.frames_ok + c.frames_missed, last - first + 1);
    // At BER 1e-3 a 22-byte frame survives with p ~ 0.84: most frames must still get through.
    EXPECT_GT(c.frames_ok, sent.messages.size() * 3 / 4);
    total_sent += sent.messages.size();
    total_ok += c.frames_ok;
    total_rejected += c.rejected_frames();
  }
  EXPECT_EQ(false_accepts, 0u);
  EXPECT_EQ(total_sent, 200'000u);
  RecordProperty("frames_sent", std::to_string(total_sent));
  RecordProperty("frames_ok", std::to_string(total_ok));
  RecordProperty("frames_rejected", std::to_string(total_rejected));
  std::printf("corruption run: sent %llu, accepted %llu, rejected %llu, false accepts %llu\n",
              static_cast<unsigned long long>(total_sent),
              static_cast<unsigned long long>(total_ok),
              static_cast<unsigned long long>(total_rejected),
              static_cast<unsigned long long>(false_accepts));
}

}  // namespace
}  // namespace wmr::serial::test
