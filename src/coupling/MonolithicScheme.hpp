#pragma once
// The monolithic scheme (AeroelasticScheme.hpp): fluid, cell volumes, interior mesh and modal
// state as one ODE system (MonolithicAeroelasticSystem), advanced by one SUNDIALS integrator per
// step: ARKODE IMEX with the structure explicit, or fully implicit (DIRK, CVODE BDF; GMRES or KLU
// direct on the assembled coupled Jacobian).
#include "coupling/AeroelasticScheme.hpp"

namespace aeromol::coupling {

template <int Dim> class MonolithicScheme final : public AeroelasticScheme<Dim> {
public:
  MonolithicScheme(AeroelasticProblem<Dim> problem, const std::vector<double>& steady_state, const MarchOptions& march,
                   MonolithicOptions options);
  void step() override;
  const char* name() const override {
    return toString(split_ == MonolithicSplit::StructureExplicit ? CouplingSchemeKind::MonolithicImex
                                                                 : CouplingSchemeKind::MonolithicImplicit);
  }
  std::vector<double> conserved() const override { return system_->conserved(this->y_.data()); }
  mesh::StructuredBlock currentMesh() const override { return system_->mesh(this->y_.data()); }
  long jacobianEvaluations() const override { return system_->jacobianEvaluations(); }
  long flowSteps() const override { return 0; }  // no separate flow solves
  void readState(const io::CheckpointReader& r) override;
  const MonolithicAeroelasticSystem<Dim>& system() const { return *system_; }
  MonolithicAeroelasticSystem<Dim>& system() { return *system_; }

private:
  static MarchOptions withIntegrator(MarchOptions m, MonolithicSplit split);
  std::vector<double> loads(const std::vector<double>& y, AeroelasticSample& s) const;
  time::OdeSystem& odeSystem() override { return *system_; }
  typename FlowPreconditioner<Dim>::State preconditionerState() const override {
    return system_->preconditionerState();
  }
  void restorePreconditioner(const typename FlowPreconditioner<Dim>::State& s) override {
    system_->restorePreconditionerState(s);
  }
  MonolithicSplit split_;
  std::unique_ptr<MonolithicAeroelasticSystem<Dim>> system_;
};

// The monolithic ODE system of a scheme, or null for a partitioned one.
template <int Dim> MonolithicAeroelasticSystem<Dim>* monolithicSystemOf(AeroelasticScheme<Dim>& scheme) {
  auto* m = dynamic_cast<MonolithicScheme<Dim>*>(&scheme);
  return m ? &m->system() : nullptr;
}

}  // namespace aeromol::coupling
