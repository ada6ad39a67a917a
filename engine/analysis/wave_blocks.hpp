#pragma once
// Amplitude and frequency of a wave, block by block (docs/analysis.md, "Estimates with errors"):
// the span cut into blocks of a fixed duration, each block's amplitude and dominant frequency,
// then their mean and the trend of the log amplitude, each with an error from the scatter over
// blocks. A block's amplitude does not depend on how many blocks there are, so a longer span
// narrows an interval without moving its value (unlike the whole window's spectral peak
// 2 |X(f)| / sum w, which grows with the span for a wave of wandering phase).
#include <cstddef>
#include <span>
#include <vector>

#include "analysis/analysis_config.hpp"
#include "analysis/estimators.hpp"

namespace chutewave::analysis {

struct BlockOptions {
  double block_s = 1.0;        // duration of one block, s
  std::size_t min_blocks = 5;  // fewest blocks an estimate over blocks may rest on
  double confidence = default_confidence;
  WindowFunction window = WindowFunction::hann;  // of each block's spectrum
  int pad_factor = 8;                            // of each block's spectrum (spectrum.hpp)
};

// One value per block. Blocks are [k L, (k + 1) L), L = round(block_s / dt) samples, from the
// first sample on; a last, incomplete block is left out, so the blocks of a span are the first
// blocks of any longer span that starts at the same sample.
struct Blocks {
  std::size_t block_samples = 0;  // L
  double block_s = 0.0;           // L dt, s
  std::vector<double> t_mid;      // centre of each block, s from the first sample
  // sqrt(2) x the standard deviation (divisor L) of the block less its least-squares line: the
  // amplitude A of a sinusoid. The line takes part of the sinusoid with it, up to 3 / (pi P)^2 of
  // A for P periods per block (1.2 % at P = 5, 0.3 % at P = 10; it depends on the phase at the
  // block's start). Noise of deviation sigma adds in quadrature: sqrt(A^2 + 2 sigma^2).
  std::vector<double> amplitude;
  // Dominant frequency of the block's spectrum (compute_spectrum: detrended, windowed, padded,
  // refined below the bin spacing), Hz; NaN where the block has no peak. With few periods per
  // block the peak is pulled by its negative-frequency image (~1e-3 of f at 3 periods, ~1e-4 at
  // 5 to 10, for Hann); that bias is common to all blocks and is not in the error over blocks.
  std::vector<double> frequency;
};

// Cuts x (samples dt apart) into blocks. Throws std::invalid_argument if dt <= 0 or a block
// would hold fewer than 4 samples.
Blocks wave_blocks(std::span<const double> x, double dt, const BlockOptions& o = {});

// Mean block amplitude, error sd / sqrt(B) on B - 1 degrees of freedom (blocks taken as
// independent); enough needs B >= min_blocks.
Estimate amplitude_estimate(const Blocks& b, const BlockOptions& o = {});

// Least-squares slope of ln(amplitude) against block time, 1/s (negative: the wave decays at that
// rate), ordinary least-squares error on B - 2 degrees of freedom; enough needs B >= min_blocks
// and every amplitude > 0.
Estimate log_amplitude_trend(const Blocks& b, const BlockOptions& o = {});

// Mean dominant frequency over the blocks with a peak, error sd / sqrt(B') on B' - 1 degrees of
// freedom; enough needs B' >= min_blocks, every block to have a peak, and the mean frequency to
// give each block at least main_lobe_half_width(window) + 1 periods (a peak closer to zero
// frequency lies in the detrended block's DC lobe and is not resolved).
Estimate frequency_estimate(const Blocks& b, const BlockOptions& o = {});

}  // namespace chutewave::analysis
