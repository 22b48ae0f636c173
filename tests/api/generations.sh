# Generations: statistics per generation, paged with opaque tokens.
echo "== generations"
api GET "/v1/jobs/$DONE_JOB/generations?page_size=2"
expect_status 200 "the first page"
expect_jq '(.generations | length) == 2 and .total_size == 3 and (.next_page_token | length > 0)' \
  "2 of 3, with a token for the rest"
expect_jq '.generations[0] | has("best") and has("mean") and has("worst") and has("std") and
           has("wall_s") and has("evaluations_per_second") and .generation == 0' \
  "each with its statistics"
token=$(jqr .next_page_token)
api GET "/v1/jobs/$DONE_JOB/generations?page_size=2&page_token=$token"
expect_jq '(.generations | length) == 1 and .generations[0].generation == 2 and
           (has("next_page_token") | not)' "the last page: generation 2, no token"
api GET "/v1/jobs/$DONE_JOB/generations?page_token=zz"
expect_error 400 INVALID_ARGUMENT "a token this list did not give"
api GET "/v1/jobs/$DONE_JOB/generations?page_size=-1"
expect_error 400 INVALID_ARGUMENT "a negative page_size"
api GET "/v1/jobs/$DONE_JOB/generations?page_size=100000"
expect_jq '(.generations | length) == 3' "a page_size above the maximum is the maximum"
# each generation's recorded trial as an MCAP file
api GET "/v1/jobs/$DONE_JOB/generations/2/recording.mcap"
expect_status 200 "generation 2's recording"
expect_header Content-Disposition "attachment; filename=\"$DONE_JOB-gen2.mcap\"" "as a download"
expect_mcap "generation 2's recording" --robots 3 --map --rab
api GET "/v1/jobs/$DONE_JOB/generations/3/recording.mcap"
expect_error 404 NOT_FOUND "the recording of a generation not done"
api GET "/v1/jobs/job-999999/generations/0/recording.mcap"
expect_error 404 NOT_FOUND "the recording of a job that does not exist"
