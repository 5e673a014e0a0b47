#pragma once
// The partitioned schemes (AeroelasticScheme.hpp): the flow is the ALE system on a mesh that moves
// over each step from level n to the level of the structural prediction; the structure is
// advanced by the state-transition matrix (eqs. 8a-b). One coupled evaluation is
//   x^ -> wall displacement Σ q^_j S_j -> spring mesh (eqs. 3-4, or static modes) -> flow step ->
//   generalized forces u^{n+1} -> corrector x^{n+1};
// the schemes differ in the prediction, the correction, and whether the evaluation is repeated.
#include "coupling/AeroelasticScheme.hpp"
#include "coupling/AleFlowSystem.hpp"
#include "coupling/ConvergenceMeasure.hpp"
#include "motion/MeshMotion.hpp"
#include "structure/StateTransition.hpp"

namespace aeromol::coupling {

template <int Dim> class PartitionedScheme : public AeroelasticScheme<Dim> {
public:
  void step() override;
  std::vector<double> conserved() const override { return system_->conserved(this->y_.data()); }
  mesh::StructuredBlock currentMesh() const override { return this->problem_.springs.displaced(d_n_); }
  long jacobianEvaluations() const override { return system_->jacobianEvaluations(); }
  long flowSteps() const override { return flow_steps_; }
  void writeState(io::CheckpointWriter& w) const override;
  void readState(const io::CheckpointReader& r) override;

protected:
  PartitionedScheme(AeroelasticProblem<Dim> problem, const std::vector<double>& steady_state, const MarchOptions& march,
                    const PartitionedOptions& options);

  // One coupled evaluation of step n -> n+1 for the prediction x_hat.
  struct Evaluation {
    Eigen::VectorXd x_hat;    // structural prediction [q; q'] at t1
    motion::Displacements d;  // mesh of x_hat
    double min_ratio = 1.0;
    std::vector<double> y;  // flow state at t1
    AeroelasticSample sample;
    Eigen::VectorXd u, x;  // loads at t1, corrected structural state
  };
  void evaluate(Evaluation& e, double t0, double t1, bool permit_reuse);
  virtual Eigen::VectorXd predict() const = 0;
  virtual Eigen::VectorXd correct(const Eigen::VectorXd& x_hat, const Eigen::VectorXd& u_np1) const = 0;
  // Further evaluations of the same step (strong coupling); none by default.
  virtual void iterate(Evaluation&, double, double) {}

  time::OdeSystem& odeSystem() override { return *system_; }
  typename FlowPreconditioner<Dim>::State preconditionerState() const override {
    return system_->preconditionerState();
  }
  void restorePreconditioner(const typename FlowPreconditioner<Dim>::State& s) override {
    system_->restorePreconditionerState(s);
  }

  structure::StateTransitionIntegrator stm_;

private:
  // Loads of the flow state y at t; x_struct: the structural state at t (for wall_velocity_from_structure).
  std::vector<double> loads(double t, const std::vector<double>& y, AeroelasticSample& s,
                            const Eigen::VectorXd* x_struct);
  // Spring mesh of level n+1 for the structural prediction x_hat (checked for folded cells).
  motion::Displacements meshFor(const Eigen::VectorXd& x_hat, double t1, double& min_ratio);
  // One flow step from y_ over [t0, t1] on the mesh moving from level n to `next`.
  std::vector<double> flowStep(double t0, double t1, const mesh::StructuredBlock& next, bool permit_reuse,
                               const Eigen::VectorXd& x_hat);

  PartitionedOptions options_;
  motion::PiecewiseLinearMotion motion_;
  std::unique_ptr<AleFlowSystem<Dim>> system_;
  structure::ModeShapes static_shapes_;  // per mode: static spring response (static_mode_mesh)
  motion::Displacements d_n_, d_nm1_;
  long flow_steps_ = 0;
};

template <int Dim> class StaggeredScheme final : public PartitionedScheme<Dim> {
public:
  StaggeredScheme(AeroelasticProblem<Dim> p, const std::vector<double>& steady, const MarchOptions& m,
                  const PartitionedOptions& o)
      : PartitionedScheme<Dim>(std::move(p), steady, m, o) {}
  const char* name() const override { return toString(CouplingSchemeKind::Staggered); }

private:
  Eigen::VectorXd predict() const override { return this->stm_.step(this->x_n_, this->u_n_); }
  Eigen::VectorXd correct(const Eigen::VectorXd& x_hat, const Eigen::VectorXd&) const override { return x_hat; }
};

template <int Dim> class StmScheme : public PartitionedScheme<Dim> {
public:
  StmScheme(AeroelasticProblem<Dim> p, const std::vector<double>& steady, const MarchOptions& m,
            const PartitionedOptions& o)
      : PartitionedScheme<Dim>(std::move(p), steady, m, o) {}
  const char* name() const override { return toString(CouplingSchemeKind::Stm); }

protected:
  Eigen::VectorXd predict() const override { return this->stm_.predict(this->x_n_, this->u_n_, this->u_nm1_); }
  Eigen::VectorXd correct(const Eigen::VectorXd&, const Eigen::VectorXd& u_np1) const override {
    return this->stm_.correct(this->x_n_, u_np1, this->u_n_);
  }
};

// Fixed point on the interface displacement q^{n+1}: H(q) = the corrector's q after a flow step
// on the mesh of q, started from the STM prediction.
template <int Dim> class SubiteratedScheme final : public StmScheme<Dim> {
public:
  SubiteratedScheme(AeroelasticProblem<Dim> p, const std::vector<double>& steady, const MarchOptions& m,
                    const PartitionedOptions& o, const SubiterationOptions& s)
      : StmScheme<Dim>(std::move(p), steady, m, o),
        options_(s),
        acceleration_(makeInterfaceAcceleration(s.acceleration)),
        convergence_{s.tolerance} {}
  const char* name() const override { return toString(CouplingSchemeKind::Subiterated); }

private:
  void iterate(typename PartitionedScheme<Dim>::Evaluation& e, double t0, double t1) override;
  SubiterationOptions options_;
  std::unique_ptr<InterfaceAcceleration> acceleration_;
  RelativeConvergence convergence_;
};

}  // namespace aeromol::coupling
