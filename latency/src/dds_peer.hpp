#pragma once

// The two DDS sides of the ping-pong, each in its own process, every participant from
// wmr::dds::ParticipantFactory with the XML profiles file of the chosen transport.
//
// ping: writes seq 0..warmup+count-1 on the ping topic and takes the echo's answers on the reply
//   topic; RTT = (CLOCK_MONOTONIC when the answer was taken) - (just before write()).
//   afap: one round trip in flight; with listener dispatch the reply listener writes the next ping
//   itself (no thread hand-off), with waitset dispatch the main thread waits on a WaitSet.
//   rate: a PeriodicExecutor (absolute deadlines) writes at rate_hz; replies are taken by the
//   listener or by a WaitSet thread. Writes a result JSON (o.out) with every measured RTT.
// relay: one link of a chain (--relays N): forwards the pings from domain o.domain to
//   o.to_domain and the answers back, each from the listener that took it.
// echo: answers each ping at once, from the listener or from a WaitSet loop, until SIGTERM /
//   SIGINT or max_seconds; writes its CPU time and deadline misses (o.out) at exit.
//
// Payload "sensor": wmr::msg::SensorSample pinged, wmr::msg::Command answered (the control loop's
// own round trip, topics wmr/sensor and wmr/command). Payload N bytes: wmr::latency::BlobPing /
// BlobEcho with N bytes of data each way (topics wmr/latency/ping, wmr/latency/echo). Both use
// the shipped endpoint profiles wmr_sensor[_lockstep]_* (ping) and wmr_command[_lockstep]_*
// (answer).

#include <cstddef>
#include <string>

#include "options.hpp"

namespace wmr::app {
class StopSignal;
}

namespace wmr::latency {

// Seqs at and above this are start-up handshakes (not measured).
inline constexpr unsigned long long kHandshakeSeqBase = 1ULL << 62;

// The CDR size of one ping of this payload ("sensor" or a size), encapsulation included: what the
// raw UDP baseline sends. Creates no DDS entity.
std::size_t PingSerializedBytes(const std::string& payload);

// Both return the process exit code; set-up errors throw.
int RunDdsPing(const PeerOptions& o);
int RunDdsEcho(const PeerOptions& o, app::StopSignal& stop);
int RunDdsRelay(const PeerOptions& o, app::StopSignal& stop);

}  // namespace wmr::latency
