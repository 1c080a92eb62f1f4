/// @file divecore.hpp Umbrella header: the whole divecore library.
#pragma once

#include "abduction.hpp"
#include "body.hpp"
#include "elliptic.hpp"
#include "elliptic_f.hpp"
#include "kick.hpp"
#include "precondition.hpp"
#include "principal_axes.hpp"
#include "quadrature.hpp"
#include "rigid_orbit.hpp"
#include "rotation.hpp"
#include "segment.hpp"
#include "divecore/version.hpp"
