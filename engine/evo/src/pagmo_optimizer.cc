// CMA-ES, xNES and NSGA-II from pagmo 2, behind the Optimizer interface (see optimizer.h for the
// two passes that keep our evaluator).
#include <boost/archive/binary_iarchive.hpp>
#include <boost/archive/binary_oarchive.hpp>
#include <boost/serialization/vector.hpp>
#include <memory>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/algorithms/xnes.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/s11n.hpp>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "swarm/optimizer.h"
#include "swarm/rng.h"

namespace swarm {

namespace {

constexpr uint64_t kPagmoSeedStream = 0x7061676d;  // "pagm"

// What the problem does when pagmo asks for a fitness.
struct Tape {
  bool recording = true;
  std::vector<Genome> recorded;                      // recording: every point asked about, in order
  const std::vector<Genome>* expected = nullptr;     // answering: the points we evaluated...
  const std::vector<Objectives>* answers = nullptr;  // ...and their objectives (ours)
  size_t next = 0;
  bool mismatch = false;
};

// pagmo minimises: ours, negated (missing objectives count as 0, the worst)
pagmo::vector_double minimised(const Objectives& o, int nobj) {
  pagmo::vector_double f(nobj, 0.0);
  for (int i = 0; i < nobj && i < static_cast<int>(o.size()); ++i) f[i] = -o[i];
  return f;
}

// The genes in [0, 1]^n; minimises -objectives.
struct GenomeProblem {
  GenomeProblem() = default;
  GenomeProblem(std::shared_ptr<Tape> tape, int n, int nobj)
      : tape_(std::move(tape)), n_(n), nobj_(nobj) {}
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    Tape& t = *tape_;
    const pagmo::vector_double none(nobj_, 0.0);
    if (t.recording) {
      t.recorded.push_back(x);
      return none;
    }
    const size_t k = t.next++;
    if (k >= t.expected->size() || (*t.expected)[k] != x) {
      t.mismatch = true;
      return none;
    }
    return minimised((*t.answers)[k], nobj_);
  }
  pagmo::vector_double::size_type get_nobj() const { return nobj_; }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(n_, 0.0), pagmo::vector_double(n_, 1.0)};
  }
  std::string get_name() const { return "swarmmap genome"; }

  std::shared_ptr<Tape> tape_;
  int n_ = 1;
  int nobj_ = 1;
};

class PagmoOptimizer final : public Optimizer {
 public:
  PagmoOptimizer(const OptimizerParams& p, const GaParams& ga, uint64_t seed, int n)
      : n_(n),
        nobj_(objective_count(p.algorithm)),
        lambda_(ga.population),
        tape_(std::make_shared<Tape>()) {
    const unsigned s = static_cast<unsigned>(derive_seed(seed, {kPagmoSeedStream}) >> 32);
    // one generation per evolve() call, with memory; no stopping on tolerances (a negative
    // tolerance is never met): the job decides when to stop
    if (p.algorithm == Algorithm::kCmaes)
      algo_ =
          pagmo::algorithm(pagmo::cmaes(1, -1, -1, -1, -1, p.sigma0, -1.0, -1.0, true, true, s));
    else if (p.algorithm == Algorithm::kXnes)
      algo_ = pagmo::algorithm(pagmo::xnes(1, -1, -1, -1, p.sigma0, -1.0, -1.0, true, true, s));
    else
      algo_ = pagmo::algorithm(pagmo::nsga2(1, 0.95, 10.0, 1.0 / n, 50.0, s));
    pop_ = empty_population();
  }

  std::vector<Genome> next(const std::vector<Genome>& evaluated,
                           const std::vector<Objectives>& fitness, int) override {
    if (pop_.size() == 0) {
      // generation 0 (random, ours): the algorithm starts from it
      for (size_t i = 0; i < evaluated.size(); ++i)
        pop_.push_back(evaluated[i], minimised(fitness[i], nobj_));
    } else {
      Tape& t = *tape_;
      t.recording = false;
      t.expected = &evaluated;
      t.answers = &fitness;
      t.next = 0;
      t.mismatch = false;
      pop_ = algo_.evolve(pop_);
      const bool ok = !t.mismatch && t.next == evaluated.size();
      t.expected = nullptr;
      t.answers = nullptr;
      if (!ok)
        throw std::logic_error(
            "optimizer: the generation evaluated is not the one the algorithm sampled");
    }
    // the next generation: what a copy of the algorithm asks about
    tape_->recording = true;
    tape_->recorded.clear();
    pagmo::algorithm probe = algo_;
    probe.evolve(pop_);
    std::vector<Genome> out = std::move(tape_->recorded);
    tape_->recorded.clear();
    if (static_cast<int>(out.size()) != lambda_)
      throw std::logic_error("optimizer: the algorithm sampled " + std::to_string(out.size()) +
                             " genomes, not " + std::to_string(lambda_));
    return out;
  }

  std::string state() const override {
    std::ostringstream os(std::ios::binary);
    {
      boost::archive::binary_oarchive oa(os);
      const std::vector<pagmo::vector_double> xs = pop_.get_x(), fs = pop_.get_f();
      oa << algo_ << xs << fs;
    }
    return os.str();
  }

  void restore(const std::string& state) override {
    std::istringstream is(state, std::ios::binary);
    std::vector<pagmo::vector_double> xs, fs;
    {
      boost::archive::binary_iarchive ia(is);
      ia >> algo_ >> xs >> fs;
    }
    if (xs.size() != fs.size()) throw std::runtime_error("optimizer state: x and f differ in size");
    pop_ = empty_population();
    for (size_t i = 0; i < xs.size(); ++i) {
      if (static_cast<int>(xs[i].size()) != n_ || static_cast<int>(fs[i].size()) != nobj_)
        throw std::runtime_error("optimizer state does not match the genome length");
      pop_.push_back(xs[i], fs[i]);
    }
  }

 private:
  pagmo::population empty_population() const {
    return pagmo::population(pagmo::problem(GenomeProblem(tape_, n_, nobj_)), 0u, 0u);
  }

  int n_;
  int nobj_;
  int lambda_;
  std::shared_ptr<Tape> tape_;
  pagmo::algorithm algo_;
  pagmo::population pop_;
};

}  // namespace

std::unique_ptr<Optimizer> make_pagmo_optimizer(const OptimizerParams& p, const GaParams& ga,
                                                uint64_t seed, int genome_length) {
  return std::make_unique<PagmoOptimizer>(p, ga, seed, genome_length);
}

}  // namespace swarm
