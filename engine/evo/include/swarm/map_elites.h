// MAP-Elites (evolution.algorithm "map_elites") as an Optimizer: each batch of the job's
// population is bred from the archive's elites by the job's emitter (Gaussian mutation, or
// iso+line, Vassiliades and Mouret 2018), evaluated as any generation is (the same trial seeds
// from identities), and offered to the archive.
//
// Noise-aware elites (evolution.archive.reevaluate, on by default): a genome's first
// evaluation is a few lucky or unlucky trials, and plain MAP-Elites keeps whatever was lucky.
// We take the rule of Justesen et al. 2019 ("MAP-Elites for noisy domains by adaptive
// sampling"): when a new genome beats a cell's incumbent, the incumbent is evaluated again
// first, on fresh trial seeds (a slot of the next batch: its seeds come from that generation
// and slot), and its quality and descriptors become the means over all its evaluations. The
// challenger takes the cell only if it still beats that better estimate; an incumbent whose
// descriptors' mean moves it to another cell moves there (competing as any genome). At most
// half of a batch re-evaluates; challengers beyond wait for the next batch.
//
// The whole state (the archive, the pending challengers, which slots re-evaluate) is in
// state(); every draw comes from a generator seeded by (job seed, generation), so a run is the
// same whatever the threads, the ranks or a resume.
#pragma once

#include <memory>

#include "swarm/archive.h"
#include "swarm/optimizer.h"

namespace swarm {

// What MAP-Elites is told of a genome: {fitness, descriptors..., trials}; empty for a genome
// with a failed trial (it is not offered).
Objectives map_elites_objectives(const ArchiveSpec& spec, const GenomeResult& r);

std::unique_ptr<Optimizer> make_map_elites(const ArchiveSpec& spec, int batch, uint64_t seed,
                                           int genome_length);

}  // namespace swarm
