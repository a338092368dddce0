#pragma once

// What one side of a ping-pong needs to know. The orchestrator passes these to its children on
// their command lines (wmr-latency ping|echo|udp-ping|udp-echo).

#include <cstddef>
#include <cstdint>
#include <string>

namespace wmr::latency {

struct PeerOptions {
  std::string transport{"udp"};  // udp (config/dds/loopback.xml), shm (shm.xml), datasharing
  std::string profiles;          // explicit Fast DDS XML file; overrides transport's file
  std::string reliability{"best_effort"};  // best_effort (default profiles) or reliable (_lockstep)
  std::string dispatch{"listener"};        // listener or waitset
  std::string payload{"sensor"};           // "sensor" (SensorSample / Command) or a size in bytes
  std::uint32_t domain{100};
  std::uint32_t to_domain{101};  // relay: the echo's side (domain: the ping's side)
  std::string mode{"afap"};      // afap (one in flight, back to back) or rate
  double rate_hz{100.0};
  std::uint64_t count{2000};       // measured round trips
  std::uint64_t warmup{100};       // round trips before them, not counted
  double reply_timeout_s{1.0};     // afap: a reply later than this is lost; rate: drain time
  double startup_timeout_s{20.0};  // to match the peer and get a first reply
  double max_seconds{120.0};       // hard bound on a child's life
  std::string out;                 // ping: result JSON; echo: stats JSON written at exit
  std::uint16_t port{0};           // udp-ping: the echo's port on 127.0.0.1
  std::string port_file;           // udp-echo: where to write the port it bound
  std::string security_dir;        // DDS Security: the PKI (empty: off)
  std::string security_identity{"latency"};
};

// Bytes of the blob payload ("sensor" is 0: the SensorSample payload). Accepts 1234, 4k, 64k
// (k = 1024). Throws std::invalid_argument for anything else or a size above 65536.
std::size_t ParsePayloadBytes(const std::string& payload);

// The shipped profiles file of a transport: loopback.xml (udp, custom), shm.xml, datasharing.xml.
std::string ProfilesFileName(const std::string& transport);

// Data sharing needs plain (fixed-size) types without a key (Fast DDS 2.9.1): with transport
// "datasharing" a blob payload is one of the fixed-size, unkeyed PlainPing/PlainEcho types of
// latency/latency.idl, so only these sizes, and not "sensor" (SensorSample is keyed).
inline constexpr std::size_t kPlainBlobSizes[] = {1024, 16384, 65536};
bool UsesPlainBlobs(const std::string& transport);
// Throws std::invalid_argument, naming the allowed payloads, for a payload the transport cannot
// carry ("sensor" or a size other than kPlainBlobSizes with "datasharing"); checks the size.
void CheckPayloadForTransport(const std::string& transport, const std::string& payload);

// The reliability's endpoint profiles: wmr_<stem>_{writer,reader} or wmr_<stem>_lockstep_...
std::string ProfileFor(const std::string& stem, const std::string& reliability, const char* role);

}  // namespace wmr::latency
