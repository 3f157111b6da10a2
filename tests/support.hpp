#pragma once
// Everything in tests/support/ at once.

#include "support/check.hpp"
#include "support/images.hpp"
#include "support/oracles.hpp"
#include "support/random.hpp"
