#pragma once
/// @file protocol.h
/// Umbrella header of the Jetson <-> Arduino serial protocol library (docs/protocol.md).
#include "cotton_rover/protocol/crc16.h"
#include "cotton_rover/protocol/frame.h"
#include "cotton_rover/protocol/messages.h"
#include "cotton_rover/protocol/units.h"
#include "cotton_rover/protocol/wire.h"
