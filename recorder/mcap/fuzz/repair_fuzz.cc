// Fuzz target on wmr-mcap's core (tools/fuzz/README.md): any bytes as a recording, through
// Diagnose (doctor), Recover and Inspect (info). Recover may reject input that is not MCAP with
// mcap::McapError; anything else escaping, a crash, a hang, an allocation beyond
// -malloc_limit_mb or a sanitizer report is a bug.
//
// Properties checked beyond that: doctor never throws, and a file it finds no error in reads
// complete with McapReader; what recover writes reads complete, holds the messages it says it
// kept (all of the file's, when doctor found no error) and has no error by doctor; info counts
// at least what recover kept.
#include <cstddef>
#include <cstdint>
#include <span>

#include "fuzz_target.hpp"
#include "wmr/mcap/byte_sink.h"
#include "wmr/mcap/doctor.h"
#include "wmr/mcap/info.h"
#include "wmr/mcap/reader.h"
#include "wmr/mcap/recover.h"

namespace mcap = wmr::mcap;

WMR_FUZZ_TARGET(mcap::McapError) {
  const std::span<const std::byte> file = std::as_bytes(bytes);
  const mcap::DoctorReport doctor = mcap::Diagnose(file);
  const bool no_error = doctor.errors() == 0 && doctor.findings_dropped == 0;
  const mcap::ReadResult read = mcap::McapReader().TryReadAll(file);
  if (no_error) {
    FUZZ_CHECK(read.recording.has_value() && read.recording->report.complete);
  }
  mcap::MemorySink sink;
  const mcap::RecoveryReport recovered = mcap::Recover(file, sink);  // McapError: not MCAP
  const mcap::ReadResult again = mcap::McapReader().TryReadAll(sink.bytes());
  FUZZ_CHECK(again.recording.has_value() && again.recording->report.complete);
  FUZZ_CHECK(again.recording->messages.size() == recovered.messages_kept);
  if (no_error) {
    FUZZ_CHECK(recovered.messages_kept == read.recording->messages.size());
  }
  FUZZ_CHECK(mcap::Diagnose(sink.bytes()).errors() == 0);
  FUZZ_CHECK(mcap::Inspect(file).messages >= recovered.messages_kept);
}
