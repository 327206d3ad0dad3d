#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cstddef>
#include <span>

#include "algo/core/result.hpp"
#include "algo/core/scalar_math.hpp"
#include "algo/primitives/kernel_model.hpp"

namespace wiper {

/// How KernelFit works and when it stops.
struct KernelFitOptions {
  std::size_t kernels = 25;          ///< N
  std::size_t max_iterations = 200;  ///< conjugate-gradient iterations (0: least squares only)
  double relative_tolerance = 1e-9;  ///< stop when an iteration lowers the error by less
  double initial_width_per_kernel = 1.25;  ///< starting h = this·N (kernel sigma 0.8 spacing)
};

/// What a fit achieved.
template <typename Scalar>
struct KernelFitReport {
  Scalar rms;                ///< RMS of model − samples after the fit
  Scalar least_squares_rms;  ///< RMS after the linear least-squares start
  std::size_t iterations;    ///< conjugate-gradient iterations taken
  std::size_t evaluations;   ///< error (and gradient) evaluations, line searches included
};

/// Fits the kernel model of Eq. (6) to samples of one period, as the paper does: all wᵢ, cᵢ,
/// hᵢ by Fletcher-Reeves nonlinear conjugate gradient on the squared error, started from the
/// linear least-squares weights for evenly spaced kernels of equal width.
///
/// The optimisation runs in scaled coordinates (w over the signal's RMS, the centre in kernel
/// spacings, h over its starting value) so that one step moves all three kinds alike; widths
/// are kept >= KernelModel's minimum by projection. Work buffers are members (no heap, no large
/// stack frames): about 16·MaxKernels² bytes in double (64 KiB for 64 kernels, 16 KiB for 32),
/// so give a KernelFit static storage.
template <typename Scalar, std::size_t MaxKernels>
class KernelFit {
 public:
  using Model = KernelModel<Scalar, MaxKernels>;

  /// phases in [0, 1) and values, one sample each. Errors, nothing written to `model`:
  /// empty_input (no samples), non_finite_input, out_of_range (a phase outside [0, 1), or
  /// kernels < 1, or values so large the squared error overflows Scalar), over_capacity
  /// (kernels > MaxKernels), degenerate_input (sizes differ, or fewer than 3 samples per
  /// kernel, or phases so bunched the least-squares system is singular).
  Result<KernelFitReport<Scalar>> fit(std::span<const Scalar> phases,
                                      std::span<const Scalar> values,
                                      const KernelFitOptions& options, Model& model) {
    WIPER_TRY(validate(phases, values, options));
    phases_ = phases;
    values_ = values;
    count_ = options.kernels;
    evaluations_ = 0;

    // Starting layout: evenly spaced centres, equal widths.
    const double start_width = std::max(
        Model::kMinimumWidth, options.initial_width_per_kernel * static_cast<double>(count_));
    width_scale_ = static_cast<Scalar>(start_width);
    double sum_squares = 0.0;
    for (const Scalar v : values) {
      sum_squares += static_cast<double>(v) * static_cast<double>(v);
    }
    const double value_rms = std::sqrt(sum_squares / static_cast<double>(values.size()));
    weight_scale_ = static_cast<Scalar>(value_rms > 0.0 ? value_rms : 1.0);
    for (std::size_t i = 0; i < count_; ++i) {
      center_[i] = static_cast<Scalar>(i);  // in kernel spacings: phase = center / N
      width_[i] = Scalar(1);                // in units of width_scale_
    }
    if (!solve_weights()) {
      return Status::degenerate_input;
    }
    const Scalar least_squares_error = energy(parameters());
    const std::array<Scalar, MaxKernels> start_weights = weight_;
    const std::array<Scalar, MaxKernels> start_centers = center_;
    const std::array<Scalar, MaxKernels> start_widths = width_;
    const std::size_t iterations = conjugate_gradient(options);
    // Centres back into [0, N) spacings before the model takes them: wild samples can drive
    // one a hundred thousand spacings out, where h·c loses the phase (kernel_fit_fuzz).
    const auto spacings = static_cast<Scalar>(count_);
    for (std::size_t i = 0; i < count_; ++i) {
      center_[i] = center_[i] - spacings * floor(center_[i] / spacings);
    }
    Scalar final_error = energy(parameters());
    // Never worse than the start: rounding in the wrap (or in a long descent on wild samples)
    // can leave the error above the least-squares one, which is then the answer
    // (kernel_fit_fuzz).
    if (!(final_error <= least_squares_error)) {
      weight_ = start_weights;
      center_ = start_centers;
      width_ = start_widths;
      final_error = least_squares_error;
    }
    const Scalar samples = static_cast<Scalar>(phases.size());
    const Scalar rms = sqrt(Scalar(2) * final_error / samples);
    const Scalar least_squares_rms = sqrt(Scalar(2) * least_squares_error / samples);
    if (!is_finite(rms) || !is_finite(least_squares_rms)) {
      return Status::out_of_range;  // found by kernel_fit_fuzz: values near 1e19 in float
    }

    std::array<GaussKernel<Scalar>, MaxKernels> kernels{};
    for (std::size_t i = 0; i < count_; ++i) {
      const Scalar h = width_[i] * width_scale_;
      kernels[i] = {weight_[i] * weight_scale_, h * center_[i] / static_cast<Scalar>(count_), h};
    }
    Result<Model> made =
        Model::create(std::span<const GaussKernel<Scalar>>(kernels.data(), count_));
    if (!made.ok()) {
      return made.status();
    }
    model = made.value();
    return KernelFitReport<Scalar>{rms, least_squares_rms, iterations, evaluations_};
  }

 private:
  // Eigen's fixed maximum sizes (no heap): at most 3·MaxKernels parameters, N×N normal equations.
  static constexpr int kMaxKernels = static_cast<int>(MaxKernels);
  using Parameters = Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, 3 * kMaxKernels, 1>;
  using Gram = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxKernels, kMaxKernels>;
  using Column = Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, kMaxKernels, 1>;

  static Status validate(std::span<const Scalar> phases, std::span<const Scalar> values,
                         const KernelFitOptions& options) {
    if (phases.empty() || values.empty()) {
      return Status::empty_input;
    }
    if (options.kernels < 1) {
      return Status::out_of_range;
    }
    if (options.kernels > MaxKernels) {
      return Status::over_capacity;
    }
    if (phases.size() != values.size() || phases.size() < 3 * options.kernels) {
      return Status::degenerate_input;
    }
    for (std::size_t j = 0; j < phases.size(); ++j) {
      if (!is_finite(phases[j]) || !is_finite(values[j])) {
        return Status::non_finite_input;
      }
      if (phases[j] < Scalar(0) || !(phases[j] < Scalar(1))) {
        return Status::out_of_range;
      }
    }
    return Status::ok;
  }

  // Parameter vector p = [w (scaled) | centre (spacings) | h (scaled)].
  Parameters parameters() const {
    Parameters p(3 * count_);
    for (std::size_t i = 0; i < count_; ++i) {
      p(index(0, i)) = weight_[i];
      p(index(1, i)) = center_[i];
      p(index(2, i)) = width_[i];
    }
    return p;
  }

  void set_parameters(const Parameters& p) {
    for (std::size_t i = 0; i < count_; ++i) {
      weight_[i] = p(index(0, i));
      center_[i] = p(index(1, i));
      width_[i] = p(index(2, i));
    }
  }

  Eigen::Index index(std::size_t block, std::size_t i) const {
    return static_cast<Eigen::Index>(block * count_ + i);
  }

  // Keeps every width at or above the model's minimum (in scaled units).
  void project(Parameters& p) const {
    const Scalar minimum = static_cast<Scalar>(Model::kMinimumWidth) / width_scale_;
    for (std::size_t i = 0; i < count_; ++i) {
      if (p(index(2, i)) < minimum) {
        p(index(2, i)) = minimum;
      }
    }
  }

  // Kernel i at sample phase φ: its offset a = h·d (d = circular centre − φ), with d.
  struct Activation {
    Scalar value;   // exp(−½a²), 0 beyond the cutoff
    Scalar a;       // h·d
    Scalar offset;  // d, in phase
  };

  Activation activation(const Parameters& p, std::size_t i, Scalar phase) const {
    const Scalar center_phase = p(index(1, i)) / static_cast<Scalar>(count_);
    // floor, not a cast: a centre driven to NaN or far out by wild samples stays defined (found
    // by kernel_fit_fuzz); the fit then refuses its non-finite error.
    const Scalar wrapped = center_phase - floor(center_phase);
    const Scalar d = Model::circular_offset(wrapped, phase);
    const Scalar a = p(index(2, i)) * width_scale_ * d;
    if (!(abs(a) < Scalar(Model::kCutoff))) {
      return {Scalar(0), a, d};
    }
    return {exp(Scalar(-0.5) * a * a), a, d};
  }

  // Linear least squares for the weights at the current centres and widths (Eq. (6) is linear
  // in w): (ΦᵀΦ + λI)w = Φᵀy, with a ridge λ far below the Gram matrix's scale.
  bool solve_weights() {
    const Parameters p = parameters();
    const auto n = static_cast<Eigen::Index>(count_);
    gram_.setZero(n, n);
    rhs_.setZero(n);
    row_.resize(n);
    for (std::size_t j = 0; j < phases_.size(); ++j) {
      for (std::size_t i = 0; i < count_; ++i) {
        row_(static_cast<Eigen::Index>(i)) = activation(p, i, phases_[j]).value;
      }
      gram_.noalias() += row_ * row_.transpose();
      rhs_.noalias() += row_ * (values_[j] / weight_scale_);
    }
    const Scalar ridge = Scalar(1e-10) * gram_.trace() / static_cast<Scalar>(count_);
    gram_.diagonal().array() += ridge;
    solver_.compute(gram_);
    if (solver_.info() != Eigen::Success || !solver_.isPositive()) {
      return false;
    }
    rhs_ = solver_.solve(rhs_);
    for (std::size_t i = 0; i < count_; ++i) {
      if (!is_finite(rhs_(static_cast<Eigen::Index>(i)))) {
        return false;
      }
      weight_[i] = rhs_(static_cast<Eigen::Index>(i));
    }
    return true;
  }

  // E(p) = ½Σ(f(φⱼ) − yⱼ)², its gradient if `gradient` is given, and the diagonal of the
  // Gauss-Newton Hessian Σ(∂f/∂p)² if `curvature` is given too.
  Scalar evaluate(const Parameters& p, Parameters* gradient, Parameters* curvature = nullptr) {
    ++evaluations_;
    if (gradient != nullptr) {
      gradient->setZero(3 * static_cast<Eigen::Index>(count_));
    }
    if (curvature != nullptr) {
      curvature->setZero(3 * static_cast<Eigen::Index>(count_));
    }
    Scalar error = Scalar(0);
    for (std::size_t j = 0; j < phases_.size(); ++j) {
      Scalar f = Scalar(0);
      for (std::size_t i = 0; i < count_; ++i) {
        activations_[i] = activation(p, i, phases_[j]);
        f = f + p(index(0, i)) * weight_scale_ * activations_[i].value;
      }
      const Scalar residual = f - values_[j];
      error = error + residual * residual / 2;
      if (gradient == nullptr) {
        continue;
      }
      const Scalar spacing = Scalar(1) / static_cast<Scalar>(count_);
      for (std::size_t i = 0; i < count_; ++i) {
        const Activation& k = activations_[i];
        if (k.value == Scalar(0)) {
          continue;
        }
        const Scalar w = p(index(0, i)) * weight_scale_;
        const Scalar h = p(index(2, i)) * width_scale_;
        // ∂f/∂w = g; ∂f/∂μ = −w·g·a·h; ∂f/∂h = −w·g·a·d. Chain rule to the scaled coordinates.
        const Scalar by_weight = k.value * weight_scale_;
        const Scalar by_center = -w * k.value * k.a * h * spacing;
        const Scalar by_width = -w * k.value * k.a * k.offset * width_scale_;
        (*gradient)(index(0, i)) += residual * by_weight;
        (*gradient)(index(1, i)) += residual * by_center;
        (*gradient)(index(2, i)) += residual * by_width;
        if (curvature != nullptr) {
          (*curvature)(index(0, i)) += by_weight * by_weight;
          (*curvature)(index(1, i)) += by_center * by_center;
          (*curvature)(index(2, i)) += by_width * by_width;
        }
      }
    }
    return error;
  }

  Scalar energy(const Parameters& p) { return evaluate(p, nullptr); }

  // Fletcher-Reeves with a Jacobi preconditioner P (the Gauss-Newton Hessian's diagonal,
  // refreshed at every restart): z = P⁻¹g, d₀ = −z₀, β = gₖ₊₁ᵀzₖ₊₁ / gₖᵀzₖ, dₖ₊₁ = −zₖ₊₁ + βdₖ.
  // Restarted along −z whenever the direction stops descending, after every 3N iterations, or
  // when a line search finds no decrease.
  std::size_t conjugate_gradient(const KernelFitOptions& options) {
    Parameters p = parameters();
    Parameters gradient;
    Parameters preconditioner;
    Scalar error = evaluate(p, &gradient, &preconditioner);
    regularise(preconditioner);
    Parameters scaled = gradient.cwiseQuotient(preconditioner);
    Parameters direction = -scaled;
    Scalar step = Scalar(0);
    std::size_t iteration = 0;
    std::size_t since_restart = 0;
    bool restarted = true;
    auto restart = [&] {
      direction = -scaled;
      restarted = true;
      since_restart = 0;
    };
    while (iteration < options.max_iterations) {
      Scalar slope = gradient.dot(direction);
      if (!(slope < Scalar(0))) {
        restart();
        slope = gradient.dot(direction);
        if (!(slope < Scalar(0))) {
          break;  // zero gradient: a stationary point
        }
      }
      if (!(step > Scalar(0))) {
        step = Scalar(1);  // a Gauss-Newton-sized step in the preconditioned metric
      }
      Parameters next;
      const Scalar next_error = line_search(p, error, direction, slope, step, next);
      if (!(next_error < error)) {
        if (restarted) {
          break;  // not even the preconditioned steepest descent finds a lower error
        }
        restart();
        step = Scalar(0);
        continue;
      }
      ++iteration;
      const Scalar decrease = error - next_error;
      const bool refresh = ++since_restart >= 3 * count_;
      Parameters next_gradient;
      error = refresh ? evaluate(next, &next_gradient, &preconditioner)
                      : evaluate(next, &next_gradient);
      if (refresh) {
        regularise(preconditioner);
      }
      p = next;
      const Scalar previous_product = gradient.dot(scaled);
      gradient = next_gradient;
      scaled = gradient.cwiseQuotient(preconditioner);
      const Scalar beta = gradient.dot(scaled) / previous_product;
      direction = -scaled + beta * direction;
      restarted = false;
      if (refresh) {
        restart();
      }
      if (decrease <= static_cast<Scalar>(options.relative_tolerance) * error) {
        break;
      }
    }
    set_parameters(p);
    return iteration;
  }

  // A diagonal entry of zero (a kernel no sample reaches) would divide by zero: floor all at a
  // small fraction of the mean.
  static void regularise(Parameters& diagonal) {
    const Scalar floor = Scalar(1e-9) * diagonal.mean() + Scalar(1e-30);
    for (Eigen::Index k = 0; k < diagonal.size(); ++k) {
      if (diagonal(k) < floor) {
        diagonal(k) = floor;
      }
    }
  }

  // Along `direction` from p: backtracks with quadratic interpolation until the Armijo
  // condition holds, or doubles the step while the error keeps falling. Returns the error at
  // `next`; `step` is left at the accepted step, the next search's first guess.
  Scalar line_search(const Parameters& p, Scalar error, const Parameters& direction, Scalar slope,
                     Scalar& step, Parameters& next) {
    constexpr int kMaxTrials = 30;
    const Scalar armijo = Scalar(1e-4);
    auto trial = [&](Scalar alpha, Parameters& out) {
      out = p + alpha * direction;
      project(out);
      return energy(out);
    };
    Scalar alpha = step;
    Scalar trial_error = trial(alpha, next);
    int trials = 1;
    if (trial_error <= error + armijo * alpha * slope) {
      // Accepted at once: try further while it keeps paying off.
      Parameters further;
      while (trials < kMaxTrials) {
        const Scalar further_error = trial(Scalar(2) * alpha, further);
        ++trials;
        if (!(further_error < trial_error)) {
          break;
        }
        alpha = Scalar(2) * alpha;
        trial_error = further_error;
        next = further;
      }
      step = alpha;
      return trial_error;
    }
    while (trials < kMaxTrials) {
      // Minimum of the parabola through E(0), E'(0) and E(α), kept within [0.1α, 0.5α].
      const Scalar curvature = trial_error - error - slope * alpha;
      Scalar shrunk = curvature > Scalar(0) ? -slope * alpha * alpha / (Scalar(2) * curvature)
                                            : Scalar(0.5) * alpha;
      if (shrunk < Scalar(0.1) * alpha) {
        shrunk = Scalar(0.1) * alpha;
      } else if (shrunk > Scalar(0.5) * alpha) {
        shrunk = Scalar(0.5) * alpha;
      }
      alpha = shrunk;
      trial_error = trial(alpha, next);
      ++trials;
      if (trial_error <= error + armijo * alpha * slope) {
        step = alpha;
        return trial_error;
      }
    }
    next = p;
    step = Scalar(0);
    return error;
  }

  std::span<const Scalar> phases_;
  std::span<const Scalar> values_;
  std::size_t count_ = 0;
  std::size_t evaluations_ = 0;
  Scalar weight_scale_ = Scalar(0);  // zero until fit(): keeps a static KernelFit in .bss
  Scalar width_scale_ = Scalar(0);
  std::array<Scalar, MaxKernels> weight_{};
  std::array<Scalar, MaxKernels> center_{};
  std::array<Scalar, MaxKernels> width_{};
  std::array<Activation, MaxKernels> activations_{};
  // The normal equations and their factorisation live here, not on the stack: N×N doubles.
  Gram gram_;
  Column rhs_;
  Column row_;
  Eigen::LDLT<Gram> solver_;
};

}  // namespace wiper
