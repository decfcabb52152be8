//! Every key a study file takes, table by table, with its type, default, unit, an example and
//! one line of documentation: the one list that `ridestudy keys` prints, that the manual's
//! study-file reference is tested against, and that the validator's checks of the tables it
//! reads by hand (a heatmap's, an event's, a synthesised profile's, a history's, the
//! coherence's, an axis's) take their keys from. The tables serde reads (`[road]`,
//! `[output]`, …) are checked against [`super::raw`]'s fields by the reference test.

/// One key of a table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Key {
    /// The key as written.
    pub key: &'static str,
    /// Its TOML type.
    pub kind: &'static str,
    /// Its default, or `required`, or `—` (none: the feature is off).
    pub default: &'static str,
    /// Its unit (empty when it has none).
    pub unit: &'static str,
    /// A line that sets it.
    pub example: &'static str,
    /// What it is.
    pub doc: &'static str,
}

/// One table of a study file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Table {
    /// Its name, as the manual's heading of its section carries it.
    pub name: &'static str,
    /// What it is, and which keys it takes beyond the listed ones.
    pub doc: &'static str,
    /// Its keys, in the order the manual lists them.
    pub keys: &'static [Key],
}

const fn key(
    key: &'static str,
    kind: &'static str,
    default: &'static str,
    unit: &'static str,
    example: &'static str,
    doc: &'static str,
) -> Key {
    Key { key, kind, default, unit, example, doc }
}

/// The names of `keys`, as an array (for the validator's constant key lists).
pub const fn names<const N: usize>(keys: &[Key]) -> [&'static str; N] {
    assert!(keys.len() == N, "the array's length is the table's number of keys");
    let mut out = [""; N];
    let mut i = 0;
    while i < N {
        out[i] = keys[i].key;
        i += 1;
    }
    out
}

/// The top level of the file.
pub const TOP: &[Key] = &[
    key(
        "name",
        "string",
        "required",
        "",
        "name = \"damper-map\"",
        "output folder name: lower-case letters, digits, - and _",
    ),
    key("model", "string", "required", "", "model = \"quarter_car\"", "quarter_car, pitch_plane, half_car or full_car"),
    key("description", "string", "\"\"", "", "description = \"c against k\"", "one line, shown by `ridestudy list`"),
    key("manual", "boolean", "false", "", "manual = true", "true: skipped by folder runs"),
    key("fixed", "table", "—", "", "[fixed]", "inputs held constant"),
    key("axes", "table", "—", "", "[axes]", "inputs swept (lists, linspace, logspace) or sampled (distributions)"),
    key("grid", "table", "—", "", "[grid]", "how the axes combine (zip groups)"),
    key(
        "road",
        "table",
        "—",
        "",
        "[road]",
        "the road: random (PSD) in the frequency domain, a profile and events in time",
    ),
    key("output", "table", "—", "", "[output]", "columns, plots, frequency responses, summary, histories"),
    key("optimize", "table", "—", "", "[optimize]", "an optimisation per point of the axes"),
    key("sample", "table", "—", "", "[sample]", "how the distribution axes are drawn"),
    key("sensitivity", "table", "—", "", "[sensitivity]", "Sobol' indices of a Sobol' sample"),
    key("time", "table", "—", "", "[time]", "makes the study a simulation in time"),
    key("dampers", "table", "—", "", "[dampers]", "damper force-velocity curves by name (time domain)"),
];

/// The value of an axis given as a table.
pub const AXIS: &[Key] = &[
    key(
        "linspace",
        "[a, b, n]",
        "—",
        "input's",
        "c = { linspace = [500.0, 5000.0, 10] }",
        "n values from a to b inclusive, evenly spaced",
    ),
    key(
        "logspace",
        "[a, b, n]",
        "—",
        "input's",
        "k = { logspace = [1e4, 1e5, 9] }",
        "n values from a to b inclusive, evenly spaced in log (a, b > 0 are values)",
    ),
    key(
        "uniform",
        "[lo, hi]",
        "—",
        "input's",
        "k = { uniform = [15000.0, 45000.0] }",
        "a distribution drawn by [sample]",
    ),
    key(
        "log_uniform",
        "[lo, hi]",
        "—",
        "input's",
        "c = { log_uniform = [500.0, 5000.0] }",
        "uniform in the logarithm, lo > 0, drawn by [sample]",
    ),
];

/// `[grid]`.
pub const GRID: &[Key] = &[key(
    "zip",
    "list of lists of axis names",
    "[] (a full product)",
    "",
    "zip = [[\"eta\", \"rho\"]]",
    "axes of a group advance together (equal lengths)",
)];

/// `[road]`.
pub const ROAD: &[Key] = &[
    key("class", "string", "—", "", "class = \"C\"", "ISO 8608 class A … H (w = 2); instead of B; may be an axis"),
    key("B", "number", "—", "m^(3-w)", "B = 1e-6", "roughness of S_g(s) = B s^-w; instead of class; may be an axis"),
    key("w", "number", "2", "1", "w = 2.5", "waviness exponent, with B"),
    key("u", "number", "required", "m/s", "u = 25.0", "speed; may be an axis"),
    key(
        "coherence",
        "string or table",
        "required (full_car)",
        "",
        "coherence = \"isotropic\"",
        "the two tracks' coherence: identical, independent, isotropic; full_car only",
    ),
    key(
        "band",
        "[f_lo, f_hi] or \"full\"",
        "[0.5, 80]",
        "Hz",
        "band = [0.5, 30.0]",
        "band of the road statistics (and of a synthesised profile's lines)",
    ),
    key(
        "method",
        "string",
        "\"auto\"",
        "",
        "method = \"quadrature\"",
        "auto (certified), exact or quadrature (a fixed grid)",
    ),
    key("points", "integer", "512", "", "points = 1024", "frequencies of the quadrature grid"),
    key("rtol", "number", "1e-8", "1", "rtol = 1e-10", "relative tolerance of every variance (1e-13 … 0.1)"),
    key(
        "profile",
        "string or table",
        "a flat road",
        "",
        "profile = \"roads/measured.csv\"",
        "time domain: a CSV file (x, z [m]) or { synth = { seed, length } }",
    ),
    key(
        "events",
        "list of tables",
        "[]",
        "",
        "events = [{ bump = { height = 0.08, length = 0.6, at = 10.0 } }]",
        "time domain: bumps, potholes and steps on the road",
    ),
];

/// `[road] coherence = { model = "…" }`.
pub const COHERENCE: &[Key] = &[key(
    "model",
    "string",
    "required",
    "",
    "coherence = { model = \"isotropic\" }",
    "the published coherence model (isotropic: Dodds & Robson 1973)",
)];

/// `[road] profile = { synth = { … } }`.
pub const SYNTH: &[Key] = &[
    key("seed", "integer", "1", "", "profile = { synth = { seed = 7 } }", "the phases' seed (>= 0)"),
    key(
        "length",
        "number",
        "one period over [settle, duration]",
        "m",
        "profile = { synth = { length = 1000.0 } }",
        "the profile's period L",
    ),
];

/// An element of `[road] events`: a table of one key, the event's kind.
pub const EVENTS: &[Key] = &[
    key(
        "bump",
        "table",
        "—",
        "",
        "{ bump = { height = 0.08, length = 0.6, at = 10.0 } }",
        "a raised cosine added to the road",
    ),
    key(
        "pothole",
        "table",
        "—",
        "",
        "{ pothole = { depth = 0.05, length = 0.4, at = 20.0 } }",
        "a raised cosine taken from the road",
    ),
    key(
        "step",
        "table",
        "—",
        "",
        "{ step = { height = 0.03, length = 0.2, at = 5.0 } }",
        "a half cosine up (or down) to a new level",
    ),
];

/// `bump = { … }` and `step = { … }` of `[road] events`.
pub const BUMP: &[Key] = &[
    key("height", "number", "required", "m", "height = 0.08", "the height (a step's may be < 0)"),
    key("length", "number", "required", "m", "length = 0.6", "its length along the road"),
    key("at", "number", "required", "m", "at = 10.0", "where it starts, in road coordinates"),
    key("track", "string", "\"both\"", "", "track = \"left\"", "left, right or both (full car)"),
];

/// `pothole = { … }` of `[road] events`.
pub const POTHOLE: &[Key] = &[
    key("depth", "number", "required", "m", "depth = 0.05", "the depth (> 0)"),
    key("length", "number", "required", "m", "length = 0.4", "its length along the road"),
    key("at", "number", "required", "m", "at = 20.0", "where it starts, in road coordinates"),
    key("track", "string", "\"both\"", "", "track = \"right\"", "left, right or both (full car)"),
];

/// `[output]`.
pub const OUTPUT: &[Key] = &[
    key(
        "columns",
        "list of strings",
        "every column not on request",
        "",
        "columns = [\"f_u1\", \"rms_body_acc_wk\"]",
        "the outputs to compute (point, status and the inputs are always written)",
    ),
    key("plots", "list of names or tables", "[]", "", "plots = [\"heatmap\", \"pareto\"]", "the plots to draw"),
    key("frf", "boolean", "false", "", "frf = true", "write the frequency-response table (frf/)"),
    key(
        "frf_band",
        "[f_lo, f_hi]",
        "[0.1, 100]",
        "Hz",
        "frf_band = [0.5, 30.0]",
        "band of the frequency-response table",
    ),
    key("frf_points", "integer", "400", "", "frf_points = 200", "frequencies of the frequency-response table"),
    key(
        "peak_band",
        "[f_lo, f_hi]",
        "[0.1, 100]",
        "Hz",
        "peak_band = [0.5, 20.0]",
        "band of the peak search (peak_* columns)",
    ),
    key(
        "summary",
        "list of strings",
        "the swept inputs and the first outputs",
        "",
        "summary = [\"c\", \"rms_body_acc_wk\"]",
        "columns of the terminal summary",
    ),
    key(
        "summary_sort",
        "string",
        "—",
        "",
        "summary_sort = \"rms_body_acc_wk\"",
        "the summary shows the least ok rows by this column",
    ),
    key(
        "feasible",
        "list of strings",
        "—",
        "",
        "feasible = [\"rms_travel <= 0.01\"]",
        "bounds whose conjunction is the boolean feasible column",
    ),
    key(
        "cloud",
        "string",
        "—",
        "",
        "cloud = \"damper-map\"",
        "a grid study's folder beside this one, drawn behind an optimisation's trade-off curve",
    ),
    key(
        "pareto",
        "table",
        "—",
        "",
        "pareto = { columns = [\"rms_body_acc_wk\", \"dlc\"] }",
        "the boolean pareto column",
    ),
    key("reference", "table", "—", "", "[output.reference]", "published values to print beside summary columns"),
    key("history", "table", "—", "", "history = { points = [0, 12] }", "time domain: time histories of chosen points"),
];

/// `[output] pareto = { … }`.
pub const OUTPUT_PARETO: &[Key] = &[
    key(
        "columns",
        "two strings",
        "required",
        "",
        "columns = [\"rms_body_acc_wk\", \"dlc\"]",
        "the two columns, both minimised",
    ),
    key("by", "list of axis names", "[] (one group)", "", "by = [\"u\"]", "axes whose values make the groups"),
];

/// `[output] history = { … }`.
pub const HISTORY: &[Key] = &[
    key("points", "list of integers", "required", "", "points = [0, 12]", "the points' indices"),
    key("dt", "number", "0.001", "s", "dt = 0.002", "the sample step (1e-5 … 1 s)"),
];

/// A heatmap among `[output] plots`.
pub const HEATMAP: &[Key] = &[
    key("heatmap", "string", "required", "", "{ heatmap = \"rms_travel\" }", "the numeric column to colour"),
    key("x", "string", "the later of the two longest axes", "", "x = \"c\"", "the axis across"),
    key("y", "string", "the earlier of the two longest axes", "", "y = \"k\"", "the axis up"),
    key("levels", "list of numbers", "[] (no contours)", "column's", "levels = [0.005, 0.01]", "the contour levels"),
    key(
        "feasible",
        "list of strings",
        "[]",
        "",
        "feasible = [\"dlc <= 0.15\"]",
        "bounds drawn, the cells outside shaded",
    ),
    key("best", "string", "\"min\"", "", "best = \"max\"", "the cell marked: min, max or none"),
];

/// A scatter matrix among `[output] plots`.
pub const SCATTER: &[Key] = &[key(
    "scatter",
    "list of strings",
    "required",
    "",
    "{ scatter = [\"rms_body_acc_wk\", \"dlc\"] }",
    "one to four numeric outputs",
)];

/// The lines plot among `[output] plots`.
pub const LINES: &[Key] = &[key(
    "lines",
    "list of strings",
    "required",
    "",
    "{ lines = [\"f_u1\", \"f_u2\"] }",
    "one to six numeric outputs",
)];

/// A line plot among `[output] plots`.
pub const LINE: &[Key] = &[
    key("line", "string", "required", "", "{ line = \"rms_travel\" }", "the numeric column drawn"),
    key("x", "string", "the first other swept axis", "", "x = \"u\"", "the axis across"),
    key("by", "string", "— (one curve)", "", "by = \"c\"", "a curve per value of this axis (at most 8)"),
    key("panels", "string", "— (one panel)", "", "panels = \"k\"", "a panel per value of this axis (at most 6)"),
];

/// `[optimize]`.
pub const OPTIMIZE: &[Key] = &[
    key(
        "vary",
        "table of [lo, hi]",
        "required",
        "input's",
        "vary = { k = [1e4, 1e5], c = [300.0, 1e4] }",
        "the design inputs and their bounds",
    ),
    key("minimize", "string", "required (or maximize)", "", "minimize = \"rms_body_acc_wk\"", "the output to minimise"),
    key("maximize", "string", "required (or minimize)", "", "maximize = \"f_c\"", "the output to maximise"),
    key(
        "subject_to",
        "list of strings",
        "[]",
        "",
        "subject_to = [\"rms_travel <= 0.01\"]",
        "constraints: an input or output, <= or >=, a number",
    ),
    key(
        "pareto",
        "table",
        "—",
        "",
        "pareto = { against = \"dlc\", points = 20 }",
        "a trade-off curve against a second output",
    ),
    key("starts", "integer", "4", "", "starts = 8", "starts of the search (1 … 256), the box's centre first"),
    key("max_evaluations", "integer", "1000", "", "max_evaluations = 4000", "evaluations per start (20 … 1 000 000)"),
];

/// `[optimize] pareto = { … }`.
pub const OPTIMIZE_PARETO: &[Key] = &[
    key("against", "string", "required", "", "against = \"dlc\"", "the output traded against the objective"),
    key("points", "integer", "required", "", "points = 20", "points of the curve"),
];

/// `[sample]`.
pub const SAMPLE: &[Key] = &[
    key("method", "string", "\"sobol\"", "", "method = \"lhs\"", "sobol (n a power of two), lhs or random"),
    key("n", "integer", "required", "", "n = 4096", "samples (1 … 2^32)"),
    key("seed", "integer", "1", "", "seed = 7", "the seed of every draw (>= 0)"),
];

/// `[sensitivity]`.
pub const SENSITIVITY: &[Key] = &[
    key(
        "outputs",
        "list of strings",
        "required",
        "",
        "outputs = [\"rms_body_acc_wk\", \"dlc\"]",
        "the numeric outputs whose indices are estimated",
    ),
    key("bootstrap", "integer", "1000", "", "bootstrap = 500", "resamples of the confidence half-widths (2 … 100 000)"),
];

/// `[time]`.
pub const TIME: &[Key] = &[
    key(
        "duration",
        "number",
        "the profile's length at the largest speed, or one period of a synthesised road",
        "s",
        "duration = 10.0",
        "simulated time",
    ),
    key("settle", "number", "0", "s", "settle = 2.0", "time left out of the statistics"),
    key("rtol", "number", "1e-6", "1", "rtol = 1e-5", "relative tolerance of every RMS and VDV (1e-8 … 1e-2)"),
    key(
        "tyre_lift_off",
        "boolean",
        "true",
        "",
        "tyre_lift_off = false",
        "the tyre cannot pull (its total load is clipped at 0)",
    ),
];

/// A curve of `[dampers]`: `name = { v = [...], f = [...] }`.
pub const CURVE: &[Key] = &[
    key(
        "v",
        "list of numbers",
        "required",
        "m/s",
        "v = [-1.0, 0.0, 1.0]",
        "compression velocities, strictly increasing (2 to 12)",
    ),
    key("f", "list of numbers", "required", "N", "f = [-3000.0, 0.0, 1500.0]", "forces, non-decreasing, F(0) = 0"),
];

/// Every table, in the order of the manual.
pub const TABLES: &[Table] = &[
    Table { name: "top level", doc: "the keys before the first table", keys: TOP },
    Table { name: "[fixed]", doc: "any input of the model (`ridestudy model NAME`): name = value", keys: &[] },
    Table { name: "[axes]", doc: "any input of the model: name = a list of values, or an axis table", keys: &[] },
    Table { name: "axis table", doc: "an axis given as a table of one key, in [axes]", keys: AXIS },
    Table { name: "[grid]", doc: "how the axes combine", keys: GRID },
    Table { name: "[road]", doc: "the road", keys: ROAD },
    Table { name: "coherence table", doc: "[road] coherence given as a table", keys: COHERENCE },
    Table {
        name: "synth table",
        doc: "[road] profile = { synth = { … } }: a profile synthesised from the PSD",
        keys: SYNTH,
    },
    Table { name: "[road] events", doc: "each event is a table of one key, its kind", keys: EVENTS },
    Table { name: "bump", doc: "the keys of a bump event", keys: BUMP },
    Table { name: "pothole", doc: "the keys of a pothole event", keys: POTHOLE },
    Table { name: "step", doc: "the keys of a step event (the same as a bump's)", keys: BUMP },
    Table { name: "[output]", doc: "what to compute, draw and show", keys: OUTPUT },
    Table { name: "[output] pareto", doc: "the boolean pareto column", keys: OUTPUT_PARETO },
    Table { name: "[output] history", doc: "time histories (time domain)", keys: HISTORY },
    Table { name: "[output.reference]", doc: "a summary column = one published value per point", keys: &[] },
    Table { name: "heatmap table", doc: "a heatmap among [output] plots", keys: HEATMAP },
    Table { name: "scatter table", doc: "a scatter matrix among [output] plots", keys: SCATTER },
    Table { name: "lines table", doc: "the lines plot among [output] plots", keys: LINES },
    Table { name: "line table", doc: "a line plot among [output] plots", keys: LINE },
    Table { name: "[optimize]", doc: "a design optimisation per point of the axes", keys: OPTIMIZE },
    Table { name: "[optimize] pareto", doc: "the trade-off curve", keys: OPTIMIZE_PARETO },
    Table { name: "[sample]", doc: "how the distribution axes are drawn", keys: SAMPLE },
    Table { name: "[sensitivity]", doc: "Sobol' indices", keys: SENSITIVITY },
    Table { name: "[time]", doc: "integration in time", keys: TIME },
    Table { name: "[dampers]", doc: "a curve name = { v = [...], f = [...] }", keys: CURVE },
];

/// The table named `name`.
pub fn table(name: &str) -> Option<&'static Table> {
    TABLES.iter().find(|t| t.name == name)
}

/// The names of a table's keys.
pub fn key_names(keys: &[Key]) -> Vec<&'static str> {
    keys.iter().map(|k| k.key).collect()
}
