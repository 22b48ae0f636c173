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
