# Genomes: the best one and any generation's, as genome files.
echo "== genomes"
api GET "/v1/jobs/$DONE_JOB/genomes/best"
expect_status 200 "the best genome"
expect_jq '(.genes | length) == 43 and (.generation | type) == "number"' \
  "a genome file of the 8-3-4 network (43 genes)"
expect_header Content-Disposition 'attachment; filename="job-[0-9]+-best-genome.json"' \
  "offered as a download"
best_gen=$(jqr .generation)
api GET "/v1/jobs/$DONE_JOB/genomes/$best_gen"
expect_jq ".generation == $best_gen" "the same generation by number"
# the champion: without evolution.validation, the best training fitness, and it says so
api GET "/v1/jobs/$DONE_JOB/genomes/champion"
expect_status 200 "the champion of a job without validation"
expect_jq ".generation == $best_gen and (.provenance.chosen | test(\"training fitness\"))" \
  "is its best genome, chosen by training fitness"
api GET "/v1/jobs/$DONE_JOB/validations"
expect_jq '.validations == [] and (has("champion") | not)' "and it has no validations"
# a job validated every 2 generations on two shipped suites (4 and 8 robots): the champion is
# its validation best, a candidate's score the suites' mean, its connected fraction the lower
api POST /v1/jobs "$(quick_job api-validated 4 | jq '.swarm.robots = 4 |
  .evolution.validation = {"suites": ["validation_floors", "validation8"], "every": 2, "top": 2,
                           "seeds": 1}')"
expect_status 201 "submit a job with evolution.validation"
vjob=$(jqr .id)
wait_until "/v1/jobs/$vjob" '.state == "SUCCEEDED"' 300 "it SUCCEEDS"
api GET "/v1/jobs/$vjob/validations"
expect_status 200 "its validations"
expect_jq '.suite == "validation_floors+validation8" and ([.validations[].generation] == [1, 3]) and
           all(.validations[]; (.candidates | length) == 2 and .candidates[0].score == .score) and
           (.champion.score == ([.validations[].score] | max))' \
  "generations 1 and 3, two candidates each, the champion the best score"
expect_jq 'all(.validations[].candidates[]; (.per_suite | length) == 2 and
             (.score - (.per_suite | map(.score) | add / 2) | fabs) < 1e-12 and
             .connected_fraction == (.per_suite | map(.connected_fraction) | min))' \
  "each candidate's score the two suites' mean, its connected fraction the lower"
champ_gen=$(jqr .champion.generation)
api GET "/v1/jobs/$vjob/genomes/champion"
expect_status 200 "the validation champion"
expect_jq ".generation == $champ_gen and .provenance.validation.suite == \"validation_floors+validation8\" and
           (.provenance.chosen | test(\"validation champion\"))" "is the generation its validation chose"
expect_header Content-Disposition 'attachment; filename="job-[0-9]+-champion-genome.json"' \
  "offered as a download"
api POST /v1/jobs "$(quick_job api-bad-validation 4 | jq '.evolution.validation = {"suite": "heldout", "top": 20}')"
expect_error 400 INVALID_ARGUMENT "a validation asking for too many candidates"
expect_jq '[.error.details[].field] | index("evolution.validation.top") != null' "naming the field"
api POST /v1/jobs "$(quick_job api-bad-validation 4 | jq '.evolution.validation = {"suite": "../configs/suites/heldout.json"}')"
expect_error 400 INVALID_ARGUMENT "a validation suite given as a path"
api DELETE "/v1/jobs/$vjob"
expect_status 200 "DELETE the validated job (clean-up)"
api GET "/v1/jobs/$DONE_JOB/genomes/3"
expect_error 404 NOT_FOUND "a generation not done"
api GET "/v1/jobs/$DONE_JOB/genomes/x"
expect_error 400 INVALID_ARGUMENT "not a number"
api GET "/v1/jobs/$DONE_JOB/metrics?generation=best"
expect_jq '(.mean | has("coverage")) and (.trials | length) == 1 and .job != null' \
  "the best genome's metrics"
# the genomes shipped with the product
api GET /v1/genomes
expect_status 200 "the shipped genomes"
expect_jq '[.genomes[].name] | index("explore") != null and index("explore_map") != null and index("report") != null and index("coverage") != null' \
  "explore, explore_map, report and coverage among them"
expect_jq 'all(.genomes[]; (.provenance | type) == "object" and (.fitness | type) == "number")' \
  "each with its fitness and provenance"
api GET /v1/genomes/explore
expect_jq '.format == "swarmmap.genome" and .network.type == "elman" and .job.fitness.name == "exploration"' \
  "the explore genome: an Elman network evolved for exploration"
api GET /v1/genomes/nothing
expect_error 404 NOT_FOUND "a genome not shipped"
