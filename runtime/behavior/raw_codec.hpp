#pragma once
// The "raw" wire format of Simulink's Instrument Control TCP/IP Send/Receive blocks: a frame is
// a fixed number of numeric elements with no header. Element type and byte order come from the
// config on both ends (the toolbox's blocks default to big-endian; we default to little).
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "hal/result.hpp"
#include "runtime/core/raw_format.hpp"

namespace imp::behavior {

// Values out of an integer type's range are clamped (a uint8 counter saturates at 255).
void encodeFrame(const RawFormat& format, std::span<const double> values, std::uint8_t* out);
// Fails on a non-finite element: raw frames cannot be checked otherwise, and a NaN/Inf where
// the model sends numbers means the two ends disagree on type, order or element count.
Status decodeFrame(const RawFormat& format, const std::uint8_t* in, std::span<double> values);

// The event sequence number a state frame echoes (a raw frame's seq element, a JSON line's
// "seq"), as the snapshot's lastEventSeq. Whatever the peer sent: negative -> 0, beyond 2^64
// -> the largest (a double that large converted as it is would be undefined behaviour).
std::uint64_t echoedSequence(double seq);

}  // namespace imp::behavior
