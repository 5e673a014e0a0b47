// p-k and g methods on tabulated GAFs (analysis/ClassicalFlutter): the table's interpolation order,
// the CSV round trip and its errors, the flutter point of both methods against the eigenvalue
// method, and the g method's damping closer to the true eigenvalue's than p-k's off the axis.
#define BOOST_TEST_MODULE classical_flutter
#include <boost/test/unit_test.hpp>

#include "SyntheticAeroelastic.hpp"
#include "analysis/ClassicalFlutter.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace aeromol;
using analysis::Complex;
using testing::Synthetic;

namespace {

std::vector<double> grid(double w_max, int n) {
  std::vector<double> w;
  for (int k = 0; k < n; ++k) w.push_back(w_max * k / (n - 1));
  return w;
}

double interpolationError(const analysis::GafTable& t, analysis::AeroTransfer& exact) {
  double e = 0.0;
  for (double w : {0.137, 0.55, 0.91, 1.33}) {
    const auto [g, dg] = t.at(w);
    const auto x = exact.evaluate(Complex(0.0, w), false);
    e = std::max(e, (g - x.gamma).norm() / x.gamma.norm());
  }
  return e;
}

}  // namespace

BOOST_AUTO_TEST_CASE(table_interpolation_is_fourth_order) {
  const Synthetic s;
  auto lin = s.linearized(0.5);
  const auto coarse = analysis::tabulateForces(*lin, grid(2.0, 21));
  const auto fine = analysis::tabulateForces(*lin, grid(2.0, 41));
  const double ec = interpolationError(coarse, *lin), ef = interpolationError(fine, *lin);
  BOOST_TEST(ef < 1e-4, ec << " -> " << ef);
  BOOST_TEST_MESSAGE("interpolation error " << ec << " (21 points) -> " << ef << " (41 points)");
  BOOST_TEST(ec / ef > 10.0, "halving the spacing: " << ec << " -> " << ef);  // 16 for h^4
  // At a table point it is the table.
  const auto [g, dg] = fine.at(fine.omega[7]);
  BOOST_TEST((g - fine.gamma[7]).norm() < 1e-14 * g.norm());
  BOOST_TEST((dg - fine.dgamma[7]).norm() < 1e-12 * dg.norm());
  // Without the derivatives (a table from harmonic runs): still convergent, one order less.
  analysis::GafTable no_derivative = fine;
  no_derivative.dgamma.clear();
  BOOST_TEST(interpolationError(no_derivative, *lin) < 1e-3);
  BOOST_CHECK_THROW(fine.at(2.5), std::runtime_error);
}

BOOST_AUTO_TEST_CASE(table_round_trip_and_bad_tables) {
  const Synthetic s;
  auto lin = s.linearized(0.5);
  const auto t = analysis::tabulateForces(*lin, grid(2.0, 11));
  const auto dir = std::filesystem::temp_directory_path() / "aeromol_gaf_table_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "gaf.csv").string();
  analysis::writeGafTable(path, t, 0.8);
  const auto back = analysis::readGafTable(path);
  BOOST_TEST_REQUIRE(back.omega.size() == t.omega.size());
  BOOST_TEST_REQUIRE(back.dgamma.size() == t.dgamma.size());
  for (std::size_t k = 0; k < t.omega.size(); ++k) {
    BOOST_TEST((back.gamma[k] - t.gamma[k]).norm() < 1e-11 * t.gamma[k].norm());
    BOOST_TEST((back.dgamma[k] - t.dgamma[k]).norm() < 1e-11 * t.dgamma[k].norm());
  }
  {
    std::ofstream f(dir / "bad.csv");
    f << "omega,re_gamma_1_1,im_gamma_1_1\n0,1,0\n";
  }
  try {
    analysis::readGafTable((dir / "bad.csv").string());
    BOOST_FAIL("a table with 1 of 2 m^2 entries must be refused");
  } catch (const std::invalid_argument& e) {
    BOOST_TEST(std::string(e.what()).find("bad.csv") != std::string::npos, e.what());
  }
  {
    std::ofstream f(dir / "descending.csv");
    f << "omega";
    for (int i = 1; i <= 1; ++i)
      for (int j = 1; j <= 2; ++j) f << ",re_gamma_" << i << "_" << j << ",im_gamma_" << i << "_" << j;
    f << "\n0.5,1,0,1,0\n0.2,1,0,1,0\n";
  }
  BOOST_CHECK_THROW(analysis::readGafTable((dir / "descending.csv").string()), std::invalid_argument);
  std::filesystem::remove_all(dir);
}

// Plunge/pitch tables (the forced and pulse analyses' A_ij) become Gamma in the modes: with q = C xi,
// A = C^T H C, so reading must give H = C^-T A C^-1 back in Gamma's q columns, zeros in its q'
// columns, at omega = 2 M k; two files are merged on the reduced frequencies both modes have.
BOOST_AUTO_TEST_CASE(plunge_pitch_tables_become_modal_gafs) {
  Eigen::MatrixXd C(2, 2);
  C << 0.7, -1.3, 0.4, 2.1;
  auto modal = [](double k) {
    Eigen::Matrix2cd H;
    H << Complex(1.0, k), Complex(2.0, -0.5 * k), Complex(0.5, k * k), Complex(-0.3, -k);
    return H;
  };
  const auto dir = std::filesystem::temp_directory_path() / "aeromol_plunge_pitch_test";
  std::filesystem::create_directories(dir);
  {
    // plunge at k = 0, 0.1, ..., 0.9; pitch at 0, 0.2, ..., 1.0: common 0, 0.2, 0.4, 0.6, 0.8
    std::ofstream plunge(dir / "transfer_plunge.csv"), pitch(dir / "x_pitch_run.csv");
    for (auto* f : {&plunge, &pitch}) *f << "k,A1j_re,A1j_im,A2j_re,A2j_im,input_magnitude\n";
    for (int i = 0; i <= 10; ++i) {
      const double k = 0.1 * i;
      const Eigen::Matrix2cd A = C.transpose().cast<Complex>() * modal(k) * C.cast<Complex>();
      for (int mode = 0; mode < 2; ++mode) {
        if ((mode == 0 && i == 10) || (mode == 1 && i % 2)) continue;
        (mode == 0 ? plunge : pitch) << k << "," << A(0, mode).real() << "," << A(0, mode).imag() << ","
                                     << A(1, mode).real() << "," << A(1, mode).imag() << ",1\n";
      }
    }
  }
  const auto src = analysis::readGafTables({(dir / "transfer_plunge.csv").string(), (dir / "x_pitch_run.csv").string()},
                                           0.8, &C);
  BOOST_TEST(src.format == "plunge-pitch");
  BOOST_TEST_REQUIRE(src.k.size() == 5u);
  BOOST_TEST(src.table.dgamma.empty());
  for (std::size_t n = 0; n < src.k.size(); ++n) {
    BOOST_TEST(std::abs(src.k[n] - 0.2 * static_cast<double>(n)) < 1e-12);
    BOOST_TEST(std::abs(src.table.omega[n] - 1.6 * src.k[n]) < 1e-12);
    const Eigen::MatrixXcd& g = src.table.gamma[n];
    BOOST_TEST_REQUIRE(g.rows() == 2);
    BOOST_TEST_REQUIRE(g.cols() == 4);
    BOOST_TEST((g.leftCols(2) - modal(src.k[n])).norm() < 1e-9);
    BOOST_TEST(g.rightCols(2).norm() == 0.0);
  }
  // The wing (no plunge/pitch basis) reads only tables of its own modes; fewer than four common
  // frequencies are refused; so is a file of neither mode.
  BOOST_CHECK_THROW(analysis::readGafTables({(dir / "transfer_plunge.csv").string()}, 0.8, nullptr),
                    std::invalid_argument);
  try {
    analysis::readGafTables({(dir / "transfer_plunge.csv").string()}, 0.8, &C);
    BOOST_FAIL("plunge alone must be refused");
  } catch (const std::invalid_argument& e) {
    BOOST_TEST(std::string(e.what()).find("at least 4") != std::string::npos, e.what());
  }
  std::filesystem::copy_file(dir / "x_pitch_run.csv", dir / "other.csv");
  BOOST_CHECK_THROW(analysis::readGafTables({(dir / "transfer_plunge.csv").string(), (dir / "other.csv").string()},
                                            0.8, &C),
                    std::invalid_argument);
  std::filesystem::remove_all(dir);
}

BOOST_AUTO_TEST_CASE(pk_and_g_flutter_points_are_the_eigenvalue_methods) {
  const Synthetic s;
  auto lin = s.linearized(0.5);
  // Qbar 0.1 ... 1.2 (flutter at 0.30): beyond, mode 1's damping exceeds 0.3 of its frequency, and
  // p-k's forces of undamped motion no longer keep the two branches apart.
  analysis::LinearFlutterOptions o;
  for (int k = 1; k <= 12; ++k) o.qbar.push_back(0.1 * k);
  o.reduced_model = false;
  const auto family = [&](double q) { return s.rows(q); };
  const auto exact = analysis::linearFlutter(*lin, family, o);
  BOOST_TEST_REQUIRE(exact.flutter.has_value());
  // Frequencies (flow units) up to 1.5 x the highest wind-off one over the Qbar range.
  const auto table = analysis::tabulateForces(*lin, grid(1.5 * 1.6 * 0.8 / std::sqrt(0.1), 801));
  analysis::LinearFlutterOptions co = o;
  co.eigen.max_iterations = 300;
  for (auto method : {analysis::TabulatedMethod::PK, analysis::TabulatedMethod::G}) {
    analysis::TabulatedAeroTransfer model(table, method);
    const auto r = analysis::linearFlutter(model, 2, family, co);
    BOOST_TEST_REQUIRE(r.failure.empty(), r.failure);
    BOOST_TEST_REQUIRE(r.flutter.has_value());
    BOOST_TEST(std::abs(r.flutter->qbar - exact.flutter->qbar) < 1e-6 * exact.flutter->qbar,
               analysis::methodName(method) << ": " << r.flutter->qbar << " vs " << exact.flutter->qbar);
    BOOST_TEST(std::abs(r.flutter->omega - exact.flutter->omega) < 1e-6);
    // Off the axis: the g method's damping is the true one to first order in sigma, p-k's is not.
    if (method == analysis::TabulatedMethod::G) {
      analysis::TabulatedAeroTransfer pk(table, analysis::TabulatedMethod::PK);
      const auto rpk = analysis::linearFlutter(pk, 2, family, co);
      double worst_g = 0.0, worst_pk = 0.0;
      for (std::size_t b = 0; b < 2; ++b)
        for (std::size_t k = 0; k < exact.branches[b].size(); ++k) {
          worst_g = std::max(worst_g, std::abs(r.branches[b][k].sigma - exact.branches[b][k].sigma));
          worst_pk = std::max(worst_pk, std::abs(rpk.branches[b][k].sigma - exact.branches[b][k].sigma));
        }
      BOOST_TEST_MESSAGE("largest damping error off the axis: g " << worst_g << ", p-k " << worst_pk);
      BOOST_TEST(worst_pk > 1e-4, "p-k's damping should differ off the axis: " << worst_pk);
      BOOST_TEST(worst_g < 0.2 * worst_pk, "g " << worst_g << " vs p-k " << worst_pk);
    }
  }
}
