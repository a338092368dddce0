#pragma once

// The floor: a raw UDP ping-pong between two processes on 127.0.0.1 (sockets are bound to and
// send to 127.0.0.1 only; there is no option for another address). One datagram of the DDS
// payload's serialized size each way, one in flight, recv() blocking in poll().
//   udp-echo: binds 127.0.0.1:0, writes the port to o.port_file, answers every datagram from
//     127.0.0.1 with the same bytes until SIGTERM/SIGINT or max_seconds; stats JSON to o.out.
//   udp-ping: sends warmup + count datagrams to 127.0.0.1:o.port; result JSON to o.out.

#include <cstddef>

#include "options.hpp"

namespace wmr::app {
class StopSignal;
}

namespace wmr::latency {

int RunUdpPing(const PeerOptions& o, std::size_t bytes);
int RunUdpEcho(const PeerOptions& o, app::StopSignal& stop);

}  // namespace wmr::latency
