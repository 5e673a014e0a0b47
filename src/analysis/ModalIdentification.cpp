#include "analysis/ModalIdentification.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>

namespace aeromol::analysis {

double DampedMode::amplitude() const { return std::hypot(a, b); }

double ModalFit::evaluate(double t) const {
  double v = a0;
  for (const auto& m : modes) v += std::exp(m.sigma * t) * (m.a * std::cos(m.omega * t) + m.b * std::sin(m.omega * t));
  return v;
}

namespace {

double uniformStep(const std::vector<double>& t) {
  if (t.size() < 2) throw std::invalid_argument("modal identification: fewer than two samples");
  const double dt = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  for (std::size_t k = 1; k < t.size(); ++k)
    if (std::fabs(t[k] - t[k - 1] - dt) > 1e-6 * dt)
      throw std::invalid_argument("modal identification: samples are not uniformly spaced (at sample " +
                                  std::to_string(k) + ")");
  return dt;
}

// Linear least squares for a0, a_j, b_j given the poles.
void fitAmplitudes(const std::vector<double>& tau, const std::vector<double>& q, ModalFit& f) {
  const auto n = static_cast<Eigen::Index>(q.size());
  const auto m = static_cast<Eigen::Index>(f.modes.size());
  Eigen::MatrixXd X(n, 1 + 2 * m);
  Eigen::VectorXd y(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double t = tau[static_cast<std::size_t>(k)];
    y(k) = q[static_cast<std::size_t>(k)];
    X(k, 0) = 1.0;
    for (Eigen::Index j = 0; j < m; ++j) {
      const auto& md = f.modes[static_cast<std::size_t>(j)];
      X(k, 1 + 2 * j) = std::exp(md.sigma * t) * std::cos(md.omega * t);
      X(k, 2 + 2 * j) = std::exp(md.sigma * t) * std::sin(md.omega * t);
    }
  }
  const Eigen::VectorXd c = X.colPivHouseholderQr().solve(y);
  f.a0 = c(0);
  for (Eigen::Index j = 0; j < m; ++j) {
    f.modes[static_cast<std::size_t>(j)].a = c(1 + 2 * j);
    f.modes[static_cast<std::size_t>(j)].b = c(2 + 2 * j);
  }
}

double relativeResidual(const std::vector<double>& tau, const std::vector<double>& q, const ModalFit& f) {
  double mean = 0.0;
  for (double v : q) mean += v;
  mean /= static_cast<double>(q.size());
  double r = 0.0, s = 0.0;
  for (std::size_t k = 0; k < q.size(); ++k) {
    r += std::pow(f.evaluate(tau[k]) - q[k], 2);
    s += std::pow(q[k] - mean, 2);
  }
  return s > 0 ? std::sqrt(r / s) : std::sqrt(r);
}

}  // namespace

ModalFit matrixPencil(const std::vector<double>& t, const std::vector<double>& q, int modes) {
  if (t.size() != q.size()) throw std::invalid_argument("modal identification: t and q differ in length");
  const double dt = uniformStep(t);
  const int M = 2 * modes + 1;
  // Decimate long records: the pencil needs only a few samples per period of the fastest mode, and
  // the SVD cost grows with the square of the record length.
  std::size_t stride = std::max<std::size_t>(1, q.size() / 600);
  std::vector<double> y;
  for (std::size_t k = 0; k < q.size(); k += stride) y.push_back(q[k]);
  const auto N = static_cast<Eigen::Index>(y.size());
  const Eigen::Index L = N / 3;
  if (L < M + 1 || N - L < M + 1)
    throw std::invalid_argument("modal identification: too few samples (" + std::to_string(q.size()) + ") for " +
                                std::to_string(modes) + " modes");
  Eigen::MatrixXd H(N - L, L + 1);
  for (Eigen::Index r = 0; r < N - L; ++r)
    for (Eigen::Index c = 0; c <= L; ++c) H(r, c) = y[static_cast<std::size_t>(r + c)];
  Eigen::BDCSVD<Eigen::MatrixXd> svd(H, Eigen::ComputeThinV);
  const Eigen::MatrixXd V = svd.matrixV().leftCols(M);
  const Eigen::MatrixXd V1 = V.topRows(L), V2 = V.bottomRows(L);
  const Eigen::MatrixXd P = V1.completeOrthogonalDecomposition().solve(V2);
  // Eigenvalues of P^T (rows of V are the shifted samples' coordinates).
  Eigen::EigenSolver<Eigen::MatrixXd> es(P.transpose());
  const double h = dt * static_cast<double>(stride);
  std::vector<std::complex<double>> poles;
  for (Eigen::Index i = 0; i < M; ++i) poles.push_back(std::log(es.eigenvalues()(i)) / h);
  ModalFit f;
  for (const auto& s : poles)
    if (s.imag() > 1e-9) f.modes.push_back({s.real(), s.imag(), 0.0, 0.0});
  // Fewer complex pairs than asked (e.g. noise): pad with harmonics of the record length.
  const double T = t.back() - t.front();
  while (static_cast<int>(f.modes.size()) < modes)
    f.modes.push_back({0.0, 2.0 * M_PI * static_cast<double>(f.modes.size() + 1) / T, 0.0, 0.0});
  std::sort(f.modes.begin(), f.modes.end(), [](const DampedMode& a, const DampedMode& b) { return a.omega < b.omega; });
  f.modes.resize(static_cast<std::size_t>(modes));
  std::vector<double> tau(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) tau[k] = t[k] - t.front();
  fitAmplitudes(tau, q, f);
  f.relative_residual = relativeResidual(tau, q, f);
  return f;
}

ModalFit identifyModes(const std::vector<double>& t, const std::vector<double>& q, const IdentificationOptions& o) {
  ModalFit f = matrixPencil(t, q, o.modes);
  std::vector<double> tau(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) tau[k] = t[k] - t.front();
  const auto n = static_cast<Eigen::Index>(q.size());
  const auto m = static_cast<Eigen::Index>(f.modes.size());
  const Eigen::Index np = 1 + 4 * m;
  auto pack = [&](const ModalFit& g) {
    Eigen::VectorXd p(np);
    p(0) = g.a0;
    for (Eigen::Index j = 0; j < m; ++j) {
      const auto& md = g.modes[static_cast<std::size_t>(j)];
      p.segment(1 + 4 * j, 4) << md.sigma, md.omega, md.a, md.b;
    }
    return p;
  };
  auto unpack = [&](const Eigen::VectorXd& p) {
    ModalFit g;
    g.a0 = p(0);
    for (Eigen::Index j = 0; j < m; ++j) g.modes.push_back({p(1 + 4 * j), p(2 + 4 * j), p(3 + 4 * j), p(4 + 4 * j)});
    return g;
  };
  auto residual = [&](const Eigen::VectorXd& p, Eigen::VectorXd& r, Eigen::MatrixXd* J) {
    r.resize(n);
    if (J) J->resize(n, np);
    for (Eigen::Index k = 0; k < n; ++k) {
      const double t = tau[static_cast<std::size_t>(k)];
      double v = p(0);
      if (J) (*J)(k, 0) = 1.0;
      for (Eigen::Index j = 0; j < m; ++j) {
        const double s = p(1 + 4 * j), w = p(2 + 4 * j), a = p(3 + 4 * j), b = p(4 + 4 * j);
        const double e = std::exp(s * t), c = std::cos(w * t), sn = std::sin(w * t);
        const double g = e * (a * c + b * sn);
        v += g;
        if (J) {
          (*J)(k, 1 + 4 * j) = t * g;
          (*J)(k, 2 + 4 * j) = e * t * (-a * sn + b * c);
          (*J)(k, 3 + 4 * j) = e * c;
          (*J)(k, 4 + 4 * j) = e * sn;
        }
      }
      r(k) = v - q[static_cast<std::size_t>(k)];
    }
  };
  Eigen::VectorXd p = pack(f), r, r_trial;
  Eigen::MatrixXd J;
  residual(p, r, &J);
  double cost = r.squaredNorm(), lambda = 1e-3;
  for (int it = 1; it <= o.max_iterations; ++it) {
    f.iterations = it;
    const Eigen::MatrixXd JtJ = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    bool accepted = false;
    for (int tries = 0; tries < 30 && !accepted; ++tries) {
      Eigen::MatrixXd A = JtJ;
      for (Eigen::Index i = 0; i < np; ++i) A(i, i) += lambda * std::max(JtJ(i, i), 1e-30);
      const Eigen::VectorXd step = A.ldlt().solve(-g);
      const Eigen::VectorXd trial = p + step;
      residual(trial, r_trial, nullptr);
      const double c = r_trial.squaredNorm();
      if (std::isfinite(c) && c < cost) {
        const double reduction = (cost - c) / std::max(cost, 1e-300);
        p = trial;
        cost = c;
        lambda = std::max(lambda / 10.0, 1e-12);
        accepted = true;
        residual(p, r, &J);
        if (reduction < o.tolerance) f.converged = true;
      } else {
        lambda *= 10.0;
      }
    }
    if (!accepted) {
      f.converged = true;  // no descent direction left: a (local) minimum
      break;
    }
    if (f.converged) break;
  }
  ModalFit out = unpack(p);
  for (auto& md : out.modes)
    if (md.omega < 0) {  // same mode, mirrored frequency
      md.omega = -md.omega;
      md.b = -md.b;
    }
  std::sort(out.modes.begin(), out.modes.end(),
            [](const DampedMode& a, const DampedMode& b) { return a.omega < b.omega; });
  out.iterations = f.iterations;
  out.converged = f.converged;
  out.relative_residual = relativeResidual(tau, q, out);
  return out;
}

ModalFit identifyModesFrom(const std::vector<double>& t, const std::vector<double>& q, double from, int modes) {
  std::vector<double> tw, qw;
  for (std::size_t k = 0; k < t.size() && k < q.size(); ++k)
    if (t[k] >= from - 1e-12) {
      tw.push_back(t[k]);
      qw.push_back(q[k]);
    }
  IdentificationOptions o;
  o.modes = modes;
  return identifyModes(tw, qw, o);
}

}  // namespace aeromol::analysis
