// The cross-field rules a schema cannot state, each named: what validate (agreement.mjs) or the
// API (requests.mjs) may refuse that the schema accepts. Each matches a problem line
// "path: message".

export const fileRules = [
  ["elite below the population", /^evolution\.elite: must be in \[0, population - 1\]/],
  ["an optimiser's population", /^evolution\.population: \w+ needs a (population|batch)/],
  ["R&B needed", /needs R&B/],
  ["[min, max] in order", /must be \[min, max\] with/],
  ["graded_comms' ranges", /^fitness\.(soft_range_m: must be > 0|max_range_m: must)/],
  ["the map's cells", /gives more than 4,000,000 cells/],
  ["validation seeds within the suites'", /^evolution\.validation\.seeds: must be in \[1, \d+\]/],
  ["the work of a generation", /population x trials x steps x robots/],
  ["an elman network's memory", /must be >= 1 for an elman network/],
  ["connected_power for exploration", /only for fitness "exploration"/],
  ["the archive for map_elites", /^evolution\.archive: is (required by|for) map_elites/],
  ["the archive's resampling", /^evolution\.archive\.resample: must be at most half/],
  ["no validation for nsga2", /not for nsga2/],
  ["a genome that fits", /(does not fit controller|^evolution\.initial_genome: has \d+ genes)/],
  ["placement", /^(job\.)?(swarm\.robots|arenas?)(\[\d+\])?: .*(place|fit|room|spawn)/i],
  ["the spawn inside the arena", /spawn.*must lie inside the arena bounds/],
  ["GA fields for the GA", /only for algorithms? /],
  // arenas (also a job's inline arena)
  ["an obstacle inside the bounds", /lies entirely outside the arena bounds/],
  ["a range's minimum below its maximum", /minimum must be less than maximum/],
  ["a side of at most 50 m", /must span at most/],
  ["a heading range in order", /min <= max and a span <= 360 deg/],
  // genomes: the genes are what runs, the weights a copy for humans
  ["weights that agree with the genes", /^weights(\[\d+\]: disagrees with genes|: must be the \d+ weights)/],
  ["genes that fit the network", /genes: must have \d+ values for this network/],
  // robot models (and a job's sensors.ir.table): the rows in order
  ["an IR table that rises in distance and falls in value",
    /ir\.table\[\d+\]\.(distance_m: must start at 0 and increase strictly|value: must fall strictly with distance)/],
  // server config
  ["the default page within the largest", /default_page_size: must not exceed max_page_size/],
  ["event streams that leave threads for requests", /max_event_streams: must leave \d+ of http_threads/],
  ["a client's connections within all", /max_connections_per_client: must not exceed max_connections/],
];

// what only the API refuses: its server's limits (the server config's, not the document's), and
// what a request body names that must exist
export const apiRules = [
  ["the server's limits", /(beyond this server's limits\.|; at most \d+( \(limits\.\w+\))?|exceeds the server's limit|above 500000 poses)/],
];
