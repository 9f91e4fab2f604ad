#pragma once
// An arm compiled into its independent random factors g_1 g_2 ... g_K (base first), the input of
// every method: the chain product of spectra, Monte Carlo, brute force, moments and Gaussians.
#include <vector>

#include "kinerr/se2/chain.hpp"
#include "kinerr/se2/factors.hpp"

namespace kinerr {

/// The chain as factors, base first: [base] R_1 T(L_1) R_2 T(L_2) ... [tool]; identities dropped.
std::vector<SE2FactorPtr> factorize(const SE2Chain& chain);

}  // namespace kinerr
