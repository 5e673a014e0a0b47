#define BOOST_TEST_MODULE mesh_generator
#include <boost/test/unit_test.hpp>

// The built-in C-mesh generator (mesh/CMeshGenerator.hpp) and the airfoil sections
// (mesh/Airfoil.hpp): topology (wake cut, trailing and leading edge nodes), outer boundary,
// positivity and closure of the cell areas, mirror symmetry of symmetric sections, section shapes,
// the wake with a capped step (mesh.wake_max_spacing) and error messages.

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/Setup.hpp"
#include "flow/Boundary.hpp"
#include "mesh/Airfoil.hpp"
#include "mesh/CMeshGenerator.hpp"
#include "mesh/Metrics.hpp"
#include "mesh/Stretching.hpp"

using namespace aeromol::mesh;

namespace {

const std::vector<std::string> kAirfoils = {"naca0012", "naca2412", "naca64a010", "naca65a004"};

bool symmetricSection(const std::string& name) { return name != "naca2412"; }

Airfoil airfoil(const std::string& name) { return Airfoil::byName(name, aeromol::analysis::airfoilDataDirectory()); }

// The default mesh of every section, generated once.
const StructuredBlock& defaultMesh(const std::string& name) {
  static std::map<std::string, StructuredBlock> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, generateCMesh(airfoil(name), CMeshSpec{})).first;
  return it->second;
}

// Twice the signed area of a closed polygon (shoelace).
double shoelace(const std::vector<Vec3>& p) {
  double s = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Vec3& a = p[k];
    const Vec3& b = p[(k + 1) % p.size()];
    s += a[0] * b[1] - a[1] * b[0];
  }
  return 0.5 * s;
}

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

}  // namespace

BOOST_AUTO_TEST_CASE(default_spec_matches_the_paper_mesh) {
  const CMeshSpec spec;
  BOOST_TEST(spec.ni == 159);
  BOOST_TEST(spec.nj == 49);
  BOOST_TEST(spec.airfoil_points == 111);
  BOOST_TEST(spec.far_field == 15.0);
  BOOST_TEST(trailingEdgeIndex(spec) == (159 - 111) / 2);
}

BOOST_AUTO_TEST_CASE(dimensions_and_positive_areas) {
  for (const auto& name : kAirfoils) {
    const auto& b = defaultMesh(name);
    BOOST_TEST_CONTEXT(name) {
      BOOST_TEST(b.ni() == 159);
      BOOST_TEST(b.nj() == 49);
      BOOST_TEST(b.nk() == 1);
      BOOST_TEST(b.dimension() == 2);
      const auto m = computeMetrics(b);
      const double vmin = *std::min_element(m.volume.begin(), m.volume.end());
      BOOST_TEST(vmin > 0.0);
      BOOST_CHECK_NO_THROW(requirePositiveVolumes(m, name));
      for (const auto& p : b.nodes()) BOOST_TEST(p[2] == 0.0);
    }
  }
}

BOOST_AUTO_TEST_CASE(wake_cut_trailing_and_leading_edge) {
  const CMeshSpec spec;
  const int ni = spec.ni, te = trailingEdgeIndex(spec), le = (ni - 1) / 2;
  for (const auto& name : kAirfoils) {
    const auto& b = defaultMesh(name);
    BOOST_TEST_CONTEXT(name) {
      // Wake nodes coincide pairwise, exactly, and lie on y = 0 from the trailing edge to x = 1 + R.
      for (int i = 0; i < te; ++i) {
        BOOST_TEST(b.at(i, 0)[0] == b.at(ni - 1 - i, 0)[0]);
        BOOST_TEST(b.at(i, 0)[1] == b.at(ni - 1 - i, 0)[1]);
        BOOST_TEST(b.at(i, 0)[1] == 0.0);
        BOOST_TEST(b.at(i, 0)[0] > b.at(i + 1, 0)[0]);  // marching upstream towards the trailing edge
      }
      BOOST_TEST(std::fabs(b.at(0, 0)[0] - (1.0 + spec.far_field)) <= 1e-12);
      // The trailing edge: node te (lower) and ni-1-te (upper), both at (1, 0).
      for (int i : {te, ni - 1 - te}) {
        BOOST_TEST(std::fabs(b.at(i, 0)[0] - 1.0) <= 1e-12);
        BOOST_TEST(std::fabs(b.at(i, 0)[1]) <= 1e-12);
      }
      // Next to the trailing edge the nodes lie on the surface, lower and upper apart.
      BOOST_TEST(b.at(te + 1, 0)[0] < 1.0);
      BOOST_TEST(b.at(te + 1, 0)[1] < b.at(ni - 2 - te, 0)[1]);
      // Leading edge at the middle node.
      BOOST_TEST(b.at(le, 0)[0] == 0.0);
      BOOST_TEST(std::fabs(b.at(le, 0)[1]) <= 1e-15);
      for (int i = te; i <= ni - 1 - te; ++i) BOOST_TEST(b.at(i, 0)[0] >= 0.0);
      // The boundary recognition finds the same topology.
      const auto layout = aeromol::flow::detectCMesh(b, name);
      BOOST_TEST(layout.te_lower_node == te);
      BOOST_TEST(layout.te_upper_node == ni - 1 - te);
    }
  }
}

BOOST_AUTO_TEST_CASE(surface_nodes_lie_on_the_section) {
  const CMeshSpec spec;
  const int ni = spec.ni, te = trailingEdgeIndex(spec);
  for (const auto& name : kAirfoils) {
    const auto& b = defaultMesh(name);
    const auto af = airfoil(name);
    BOOST_TEST_CONTEXT(name) {
      for (int i = te; i <= (ni - 1) / 2; ++i) {
        const auto& lo = b.at(i, 0);
        const auto& up = b.at(ni - 1 - i, 0);
        BOOST_TEST(lo[0] == up[0]);
        BOOST_TEST(std::fabs(lo[1] - af.lower(lo[0])) <= 1e-15);
        BOOST_TEST(std::fabs(up[1] - af.upper(up[0])) <= 1e-15);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(outer_boundary_at_fifteen_chords) {
  // The outer boundary j = nj-1 is a semicircle of radius R = 15 about the trailing edge (1, 0)
  // ahead of the airfoil, continued by the straight lines y = -/+R over the wake, and closed by
  // the outflow lines x = 1 + R (i = 0 and i = ni-1). Its distance from mid-chord (0.5, 0) is
  // therefore between 14.5 and 15.5 on the semicircle; only the two downstream corners (16, -/+15)
  // are farther (21.6).
  const CMeshSpec spec;
  const int ni = spec.ni, nj = spec.nj, te = trailingEdgeIndex(spec);
  const double R = spec.far_field;
  for (const auto& name : kAirfoils) {
    const auto& b = defaultMesh(name);
    BOOST_TEST_CONTEXT(name) {
      double dmin = 1e300, dmax_circle = 0.0;
      for (int i = 0; i < ni; ++i) {
        const auto& p = b.at(i, nj - 1);
        const double d = std::hypot(p[0] - 0.5, p[1]);
        dmin = std::min(dmin, d);
        if (i >= te && i <= ni - 1 - te) {
          dmax_circle = std::max(dmax_circle, d);
          BOOST_TEST(std::fabs(std::hypot(p[0] - 1.0, p[1]) - R) <= 1e-12);
        } else {
          BOOST_TEST(std::fabs(std::fabs(p[1]) - R) <= 1e-12);
          BOOST_TEST(p[0] >= 1.0);
          BOOST_TEST(p[0] <= 1.0 + R + 1e-12);
        }
      }
      BOOST_TEST(dmin >= 14.0);
      BOOST_TEST(dmin <= 17.0);
      BOOST_TEST(dmax_circle >= 14.0);
      BOOST_TEST(dmax_circle <= 17.0);
      for (int j = 0; j < nj; ++j) {
        BOOST_TEST(std::fabs(b.at(0, j)[0] - (1.0 + R)) <= 1e-12);
        BOOST_TEST(std::fabs(b.at(ni - 1, j)[0] - (1.0 + R)) <= 1e-12);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(first_cell_height_is_the_requested_wall_spacing) {
  // CMeshSpec::wall_spacing is documented as the first cell height at the wall (and the case key
  // mesh.wall_spacing as "Height of the first cell at the wall, in chords"). Smoothing changes it
  // somewhat, so only a factor of 2 either way is demanded, on every airfoil node.
  const CMeshSpec spec;
  const int ni = spec.ni, te = trailingEdgeIndex(spec);
  for (const auto& name : kAirfoils) {
    const auto& b = defaultMesh(name);
    double hmin = 1e300, hmax = 0.0;
    for (int i = te; i <= ni - 1 - te; ++i) {
      const auto& w = b.at(i, 0);
      const auto& w1 = b.at(i, 1);
      const double h = std::hypot(w1[0] - w[0], w1[1] - w[1]);
      hmin = std::min(hmin, h);
      hmax = std::max(hmax, h);
    }
    BOOST_TEST_CONTEXT(name << ": first cell heights " << hmin << " .. " << hmax << ", requested "
                            << spec.wall_spacing) {
      BOOST_TEST(hmin >= 0.5 * spec.wall_spacing);
      BOOST_TEST(hmax <= 2.0 * spec.wall_spacing);
    }
  }
}

BOOST_AUTO_TEST_CASE(symmetric_sections_give_mirror_symmetric_meshes) {
  for (const auto& name : kAirfoils) {
    if (!symmetricSection(name)) continue;
    const auto& b = defaultMesh(name);
    double err = 0.0;
    for (int j = 0; j < b.nj(); ++j)
      for (int i = 0; i < b.ni(); ++i) {
        const auto& p = b.at(i, j);
        const auto& q = b.at(b.ni() - 1 - i, j);
        err = std::max({err, std::fabs(p[0] - q[0]), std::fabs(p[1] + q[1])});
      }
    BOOST_TEST_CONTEXT(name) { BOOST_TEST(err <= 1e-12); }
  }
  // The cambered section is not symmetric.
  const auto& c = defaultMesh("naca2412");
  const int le = (c.ni() - 1) / 2;
  BOOST_TEST(std::fabs(c.at(le - 20, 0)[1] + c.at(le + 20, 0)[1]) > 1e-3);
}

BOOST_AUTO_TEST_CASE(cell_areas_close_on_the_boundary_polygon) {
  // Sum of the cell areas == area inside the block's boundary polygon (j = 0 from i = 0 to ni-1,
  // i = ni-1 outwards, j = nj-1 backwards, i = 0 inwards; the wake is traversed twice and encloses
  // nothing), == area of the outer region minus the area of the airfoil polygon.
  const CMeshSpec spec;
  const int te = trailingEdgeIndex(spec);
  for (const auto& name : kAirfoils) {
    const auto& b = defaultMesh(name);
    const int ni = b.ni(), nj = b.nj();
    const auto m = computeMetrics(b);
    double total = 0.0;
    for (double v : m.volume) total += v;
    std::vector<Vec3> boundary;
    for (int i = 0; i < ni - 1; ++i) boundary.push_back(b.at(i, 0));
    for (int j = 0; j < nj - 1; ++j) boundary.push_back(b.at(ni - 1, j));
    for (int i = ni - 1; i > 0; --i) boundary.push_back(b.at(i, nj - 1));
    for (int j = nj - 1; j > 0; --j) boundary.push_back(b.at(0, j));
    const double enclosed = shoelace(boundary);

    std::vector<Vec3> outer;  // outflow line, outer boundary, outflow line, then the wake line y = 0
    for (int j = 0; j < nj; ++j) outer.push_back(b.at(0, j));
    for (int i = 1; i < ni; ++i) outer.push_back(b.at(i, nj - 1));
    for (int j = nj - 2; j >= 0; --j) outer.push_back(b.at(ni - 1, j));
    outer.push_back(b.at(te, 0));  // back along the wake to the trailing edge, then to (1 + R, 0)
    std::vector<Vec3> body;
    for (int i = te; i < ni - 1 - te; ++i) body.push_back(b.at(i, 0));
    const double a_outer = std::fabs(shoelace(outer)), a_body = std::fabs(shoelace(body));

    BOOST_TEST_CONTEXT(name) {
      BOOST_TEST(std::fabs(total - enclosed) <= 1e-10 * total);
      BOOST_TEST(std::fabs(total - (a_outer - a_body)) <= 1e-10 * total);
      // Sanity of the pieces: the outer region is about a half disc of radius 15 plus a 30 x 15
      // rectangle; the airfoil polygon is close to the section's area.
      const double R = spec.far_field;
      BOOST_TEST(a_outer == 0.5 * M_PI * R * R + 2.0 * R * R, boost::test_tools::tolerance(1e-3));
    }
  }
  // NACA 0012 area (closed trailing edge): the integral of twice the half thickness,
  //   10 t (0.2969 * 2/3 - 0.1260/2 - 0.3516/3 + 0.2843/4 - 0.1036/5) = 0.0817058 for t = 0.12.
  const auto af = airfoil("naca0012");
  double exact = 0.0;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    const double x = 0.5 * (1.0 - std::cos(M_PI * (k + 0.5) / n));
    const double dx = 0.5 * M_PI / n * std::sin(M_PI * (k + 0.5) / n);
    exact += 2.0 * af.thickness(x) * dx;
  }
  const auto& b = defaultMesh("naca0012");
  std::vector<Vec3> body;
  for (int i = te; i < b.ni() - 1 - te; ++i) body.push_back(b.at(i, 0));
  BOOST_TEST(std::fabs(shoelace(body)) == exact, boost::test_tools::tolerance(5e-3));
  const double closed_form = 1.2 * (0.2969 * 2.0 / 3.0 - 0.1260 / 2.0 - 0.3516 / 3.0 + 0.2843 / 4.0 - 0.1036 / 5.0);
  BOOST_TEST(exact == closed_form, boost::test_tools::tolerance(1e-6));
}

BOOST_AUTO_TEST_CASE(section_shapes) {
  const auto n0012 = airfoil("naca0012");
  BOOST_TEST(std::fabs(n0012.thickness(0.3) - 0.06) <= 1e-3);
  BOOST_TEST(n0012.thickness(0.0) == 0.0);
  BOOST_TEST(std::fabs(n0012.thickness(1.0)) <= 1e-15);  // closed trailing edge
  BOOST_TEST(n0012.camber(0.4) == 0.0);
  BOOST_TEST(n0012.upper(0.3) == -n0012.lower(0.3));

  const auto n2412 = airfoil("naca2412");
  BOOST_TEST(std::fabs(n2412.camber(0.4) - 0.02) <= 1e-15);
  BOOST_TEST(n2412.thickness(0.3) == n0012.thickness(0.3));
  BOOST_TEST(std::fabs(n2412.upper(0.3) - n2412.lower(0.3) - 2.0 * n0012.thickness(0.3)) <= 1e-15);

  auto maximum = [](const Airfoil& a, double& at) {
    double best = -1.0;
    for (int k = 0; k <= 10000; ++k) {
      const double x = k / 10000.0;
      if (a.thickness(x) > best) {
        best = a.thickness(x);
        at = x;
      }
    }
    return best;
  };
  double x_max = 0.0;
  const auto n64 = airfoil("naca64a010");
  const double t64 = maximum(n64, x_max);
  BOOST_TEST_MESSAGE("NACA 64A010: max half thickness " << t64 << " at x = " << x_max);
  BOOST_TEST(std::fabs(t64 - 0.05) <= 1e-3);
  BOOST_TEST(std::fabs(x_max - 0.4) <= 0.05);
  BOOST_TEST(std::fabs(n64.thickness(1.0)) <= 1e-15);  // closed by the linear ramp

  const auto n65 = airfoil("naca65a004");
  const double t65 = maximum(n65, x_max);
  BOOST_TEST_MESSAGE("NACA 65A004: max half thickness " << t65 << " at x = " << x_max);
  BOOST_TEST(std::fabs(t65 - 0.02) <= 5e-4);
  BOOST_TEST(std::fabs(n65.thickness(1.0)) <= 1e-15);
}

BOOST_AUTO_TEST_CASE(bad_airfoil_names_are_reported) {
  const std::string dir = aeromol::analysis::airfoilDataDirectory();
  for (const std::string name : {"clarky", "naca12", "naca00123", "NACA0012", "naca64a012", ""}) {
    const std::string msg = messageOf([&] { Airfoil::byName(name, dir); });
    BOOST_TEST_CONTEXT("name '" << name << "': " << msg) {
      BOOST_TEST(msg.find("mesh.airfoil") != std::string::npos);
      BOOST_TEST(msg.find('\n') == std::string::npos);
    }
  }
  // A table that cannot be found names the path.
  const std::string msg = messageOf([] { Airfoil::byName("naca64a010", "/nonexistent/dir"); });
  BOOST_TEST(msg.find("/nonexistent/dir") != std::string::npos, msg);
  // Zero thickness is refused.
  BOOST_CHECK_THROW(Airfoil::byName("naca0000", dir), std::runtime_error);
}

BOOST_AUTO_TEST_CASE(bad_specs_are_reported) {
  const auto af = airfoil("naca0012");
  auto spec_with = [](int ni, int nj, int naf) {
    CMeshSpec s;
    s.ni = ni;
    s.nj = nj;
    s.airfoil_points = naf;
    return s;
  };
  for (const CMeshSpec& s : {spec_with(160, 49, 111), spec_with(159, 49, 110), spec_with(111, 49, 111),
                             spec_with(159, 2, 111), spec_with(21, 5, 9)}) {
    const std::string msg = messageOf([&] { generateCMesh(af, s); });
    BOOST_TEST_CONTEXT(msg) { BOOST_TEST(msg.rfind("mesh:", 0) == 0); }
  }
}

BOOST_AUTO_TEST_CASE(capped_stretching_grows_geometrically_then_stays_at_the_cap) {
  const double h = 0.01, cap = 0.5, L = 15.0;
  const int n = 50;
  const auto x = cappedGeometricDistribution(h, n, L, cap);
  BOOST_TEST(x.size() == std::size_t(n + 1));
  BOOST_TEST(x.front() == 0.0);
  BOOST_TEST(x.back() == L);
  BOOST_TEST(std::fabs(x[1] - h) < 1e-9);
  // One ratio while growing, then the cap: every step is the previous one times r, or the cap.
  const double r = (x[2] - x[1]) / (x[1] - x[0]);
  BOOST_TEST(r > 1.0);
  int capped = 0;
  for (int m = 2; m <= n; ++m) {
    const double step = x[m] - x[m - 1], prev = x[m - 1] - x[m - 2];
    BOOST_TEST(step <= cap * (1.0 + 1e-9));
    const bool at_cap = std::fabs(step - cap) < 1e-9 * cap;
    if (at_cap) ++capped;
    else BOOST_TEST(std::fabs(step / prev - r) < 1e-9);
  }
  BOOST_TEST(capped >= 10);  // most of the 15 chords are covered at the cap
  // Unreachable: 20 steps of at most 0.5 cannot reach 15; a cap below the first step.
  const std::string msg = messageOf([&] { cappedGeometricDistribution(h, 20, L, cap); });
  BOOST_TEST(msg.find("cannot reach") != std::string::npos);
  BOOST_TEST(msg.find("at least 31") != std::string::npos);
  BOOST_CHECK_THROW(cappedGeometricDistribution(h, n, L, 0.5 * h), std::runtime_error);
}

BOOST_AUTO_TEST_CASE(capped_outward_steps_reach_the_far_field_at_the_cap) {
  // mesh.normal_max_spacing: every outward line grows from the wall spacing to the cap and keeps
  // it to the far field (by arc length; checked on the algebraic grid, which smoothing then moves).
  CMeshSpec spec;
  spec.ni = 81;
  spec.nj = 87;
  spec.airfoil_points = 57;
  spec.far_field = 50.0;
  spec.normal_max_spacing = 1.0;
  spec.smoothing_iterations = 0;
  const auto b = generateCMesh(airfoil("naca0012"), spec);
  for (int i = 0; i < spec.ni; ++i) {
    double largest = 0.0;
    for (int j = 0; j + 1 < spec.nj; ++j) {
      const double step = std::hypot(b.at(i, j + 1)[0] - b.at(i, j)[0], b.at(i, j + 1)[1] - b.at(i, j)[1]);
      largest = std::max(largest, step);
    }
    BOOST_TEST(largest <= 1.0 + 1e-5);  // the arc-length table's resolution
    BOOST_TEST(largest > 0.95);
    const double first = std::hypot(b.at(i, 1)[0] - b.at(i, 0)[0], b.at(i, 1)[1] - b.at(i, 0)[1]);
    BOOST_TEST(std::fabs(first - spec.wall_spacing) < 1e-3 * spec.wall_spacing);
  }
  // Smoothed, the mesh stays valid.
  spec.smoothing_iterations = 300;
  BOOST_CHECK_NO_THROW(requirePositiveVolumes(computeMetrics(generateCMesh(airfoil("naca0012"), spec)), "capped"));
  // Too few outward lines for the cap: the message names the key and the mesh.nj needed.
  spec.nj = 49;
  const std::string msg = messageOf([&] { generateCMesh(airfoil("naca0012"), spec); });
  BOOST_TEST(msg.find("mesh.normal_max_spacing = 1") != std::string::npos);
  BOOST_TEST(msg.find("mesh.nj >= ") != std::string::npos);
}

namespace {
// The 81x33 mesh (57 airfoil points) of the first-cell tests, and a line's first cell height.
CMeshSpec smallSpec() {
  CMeshSpec spec;
  spec.ni = 81;
  spec.nj = 33;
  spec.airfoil_points = 57;
  return spec;
}
double first(const StructuredBlock& b, int i) {
  return std::hypot(b.at(i, 1)[0] - b.at(i, 0)[0], b.at(i, 1)[1] - b.at(i, 0)[1]);
}
}  // namespace

// mesh.wake_cut_spacing: the first cells across the wake cut get their own height (reached over
// kWakeSpacingBlend wake nodes), the airfoil's keep the wall spacing: within 1 % on the algebraic
// grid (measured 0.5 %: the Hermite line's first step follows its parameter's speed); once smoothed (which moves every first cell, by 24 % on this mesh without the key),
// within 10 % of the unmodified mesh's times the requested ratio (measured 5 % in the wake, 7 % at
// the trailing edge). 0 leaves the mesh exactly as without the key; the mesh stays
// mirror-symmetric and valid.
BOOST_AUTO_TEST_CASE(the_wake_cut_gets_its_own_first_cell_height) {
  CMeshSpec spec = smallSpec();
  const int te = trailingEdgeIndex(spec);
  for (int smoothing : {0, 300}) {
    spec.smoothing_iterations = smoothing;
    spec.wake_cut_spacing = 0.0;
    const auto plain = generateCMesh(airfoil("naca0012"), spec);
    spec.wake_cut_spacing = 0.001;
    const auto b = generateCMesh(airfoil("naca0012"), spec);
    const double tol = smoothing == 0 ? 0.01 : 0.1, ratio = spec.wake_cut_spacing / spec.wall_spacing;
    BOOST_TEST_CONTEXT("smoothing " << smoothing) {
      for (int i = 0; i + kWakeSpacingBlend <= te; ++i)
        for (int k : {i, spec.ni - 1 - i})
          BOOST_TEST(std::fabs(first(b, k) / (ratio * first(plain, k)) - 1.0) <= tol, "wake node " << k);
      for (int i = te; i <= spec.ni - 1 - te; ++i)
        BOOST_TEST(std::fabs(first(b, i) / first(plain, i) - 1.0) <= tol, "airfoil node " << i);
      double err = 0.0;
      for (int j = 0; j < b.nj(); ++j)
        for (int i = 0; i < b.ni(); ++i)
          err = std::max({err, std::fabs(b.at(i, j)[0] - b.at(b.ni() - 1 - i, j)[0]),
                          std::fabs(b.at(i, j)[1] + b.at(b.ni() - 1 - i, j)[1])});
      BOOST_TEST(err <= 1e-12);
      // (The algebraic grid of this mesh is folded near the trailing edge with or without the key.)
      if (smoothing > 0) BOOST_CHECK_NO_THROW(requirePositiveVolumes(computeMetrics(b), "wake cut spacing"));
    }
  }
  spec.wake_cut_spacing = 0.0;
  BOOST_TEST((generateCMesh(airfoil("naca0012"), spec).nodes() == generateCMesh(airfoil("naca0012"), CMeshSpec{
      81, 33, 57, spec.far_field, spec.wall_spacing, spec.smoothing_iterations}).nodes()));
}

namespace {
// mesh.trailing_edge_spacing / mesh.leading_edge_spacing at 0.001 (a quarter of the wall spacing)
// on the algebraic grid: the edge's first cell is a quarter of the unmodified mesh's (within 1 %:
// the Hermite line's first step follows its parameter's speed), the nodes within kEdgeRegion
// chords of it lie between, every other line is unchanged, and the trailing edge's wake blend
// ends at the wall spacing.
void checkEdgeSpacing(bool trailing) {
  CMeshSpec spec = smallSpec();
  spec.smoothing_iterations = 0;
  const auto plain = generateCMesh(airfoil("naca0012"), spec);
  (trailing ? spec.trailing_edge_spacing : spec.leading_edge_spacing) = 0.001;
  const auto b = generateCMesh(airfoil("naca0012"), spec);
  const int te = trailingEdgeIndex(spec), le = (spec.ni - 1) / 2;
  const std::vector<int> edge = trailing ? std::vector<int>{te, spec.ni - 1 - te} : std::vector<int>{le};
  for (int k : edge) BOOST_TEST(std::fabs(first(b, k) / (0.25 * first(plain, k)) - 1.0) <= 0.01);
  int inside = 0;
  for (int i = 0; i < spec.ni; ++i) {
    if (std::find(edge.begin(), edge.end(), i) != edge.end()) continue;
    const double x = b.at(i, 0)[0], r = first(b, i) / first(plain, i);
    const bool on_airfoil = i > te && i < spec.ni - 1 - te;
    if (!on_airfoil) {
      if (!trailing || std::min(i, spec.ni - 1 - i) + kWakeSpacingBlend <= te)
        BOOST_TEST(std::fabs(r - 1.0) <= 0.01, "wake node " << i);
    } else if ((trailing ? 1.0 - x : x) >= kEdgeRegion) {
      BOOST_TEST(std::fabs(r - 1.0) <= 1e-12, "node " << i << " at x " << x);
    } else {
      ++inside;
      BOOST_TEST((r > 0.25 * 0.99 && r < 1.0), "node " << i << " at x " << x << ": ratio " << r);
    }
  }
  BOOST_TEST(inside >= 4);
}
}  // namespace

BOOST_AUTO_TEST_CASE(the_trailing_edge_gets_its_own_first_cell_height) { checkEdgeSpacing(true); }
BOOST_AUTO_TEST_CASE(the_leading_edge_gets_its_own_first_cell_height) { checkEdgeSpacing(false); }

BOOST_AUTO_TEST_CASE(a_capped_wake_keeps_its_step_to_the_outflow) {
  CMeshSpec spec;
  spec.ni = 147;
  spec.nj = 25;
  spec.airfoil_points = 57;
  spec.wake_max_spacing = 0.5;
  const auto b = generateCMesh(airfoil("naca0012"), spec);
  const int te = trailingEdgeIndex(spec);
  double largest = 0.0;
  for (int i = 0; i < te; ++i) {
    BOOST_TEST(b.at(i, 0)[0] == b.at(spec.ni - 1 - i, 0)[0]);  // the cut's two sides still coincide
    BOOST_TEST(b.at(i, 0)[1] == 0.0);
    largest = std::max(largest, b.at(i, 0)[0] - b.at(i + 1, 0)[0]);
  }
  BOOST_TEST(largest <= 0.5 * (1.0 + 1e-9));
  BOOST_TEST(largest > 0.49);
  BOOST_TEST(std::fabs(b.at(0, 0)[0] - 16.0) < 1e-12);
  // The trailing-edge step is the uncapped mesh's: the surface and its first wake step are kept.
  CMeshSpec plain = spec;
  plain.wake_max_spacing = 0.0;
  const auto p = generateCMesh(airfoil("naca0012"), plain);
  BOOST_TEST(std::fabs((b.at(te - 1, 0)[0] - 1.0) - (p.at(te - 1, 0)[0] - 1.0)) < 1e-12);
  BOOST_CHECK_NO_THROW(requirePositiveVolumes(computeMetrics(b), "capped wake"));
  // Too few wake points for the cap: the message names the key and the mesh.ni needed.
  spec.ni = 81;
  const std::string msg = messageOf([&] { generateCMesh(airfoil("naca0012"), spec); });
  BOOST_TEST(msg.find("mesh.wake_max_spacing = 0.5") != std::string::npos);
  BOOST_TEST(msg.find("mesh.ni >= 119") != std::string::npos);
}

namespace {
double surfaceStep(const StructuredBlock& b, int i, int k) {
  return std::hypot(b.at(i, 0)[0] - b.at(k, 0)[0], b.at(i, 0)[1] - b.at(k, 0)[1]);
}
}  // namespace

// mesh.leading_edge_surface_step / trailing_edge_surface_step: the first surface interval at the
// edge is the requested arc length on both surfaces, the other edge keeps the default
// distribution's step when unset, the points stay ordered from edge to edge, and the smoothed mesh
// has positive cells; on the cambered NACA 2412 too (each surface by its own arc length).
BOOST_AUTO_TEST_CASE(the_surface_steps_at_the_edges_are_set_by_arc_length) {
  for (const char* name : {"naca0012", "naca2412"}) {
    CMeshSpec spec;  // 159 x 49, 111 airfoil points
    const auto plain = generateCMesh(airfoil(name), spec);
    const int te = trailingEdgeIndex(spec), le = (spec.ni - 1) / 2;
    for (const auto& [h_le, h_te] : {std::pair{0.001, 0.0}, std::pair{0.0, 0.002}, std::pair{0.0015, 0.003}}) {
      spec.leading_edge_surface_step = h_le;
      spec.trailing_edge_surface_step = h_te;
      const auto b = generateCMesh(airfoil(name), spec);
      BOOST_TEST_CONTEXT(name << ", steps " << h_le << " / " << h_te) {
        // The step is the arc length; the straight distance is shorter by about h^2 / (24 r^2) at
        // the nose radius r (0.0158 chord): 1.4e-4 relative at 0.001 (measured).
        for (int side : {-1, 1}) {
          if (h_le > 0)
            BOOST_TEST(std::fabs(surfaceStep(b, le, le + side) / h_le - 1.0) < 5e-4, "leading edge, side " << side);
          else  // the default's point itself
            BOOST_TEST(std::fabs(b.at(le + side, 0)[0] - plain.at(le + side, 0)[0]) < 1e-9 * plain.at(le + side, 0)[0]);
          const int t = side < 0 ? te : spec.ni - 1 - te;
          if (h_te > 0)
            BOOST_TEST(std::fabs(surfaceStep(b, t, t - side) / h_te - 1.0) < 1e-5, "trailing edge, side " << side);
          else
            BOOST_TEST(std::fabs(b.at(t - side, 0)[0] - plain.at(t - side, 0)[0]) < 1e-9);
        }
        for (int i = te; i < le; ++i) BOOST_TEST(b.at(i, 0)[0] > b.at(i + 1, 0)[0], "lower node " << i);
        for (int i = le; i < spec.ni - 1 - te; ++i) BOOST_TEST(b.at(i, 0)[0] < b.at(i + 1, 0)[0], "upper node " << i);
        for (int i = te; i <= spec.ni - 1 - te; ++i) {
          const double x = b.at(i, 0)[0];
          BOOST_TEST(std::fabs(b.at(i, 0)[1] - (i <= le ? airfoil(name).lower(x) : airfoil(name).upper(x))) < 1e-14);
        }
        BOOST_CHECK_NO_THROW(requirePositiveVolumes(computeMetrics(b), "surface steps"));
      }
    }
  }
}
