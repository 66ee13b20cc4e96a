//! The quantities a lesson's reveal can name (`{peak_rate_rad_s}`,
//! `{ratio_to_preset:normal}`), what each needs the step to fly, and how it
//! is shown. Their values come from the app's run (`app::lessons::value`).

/// A quantity a reveal can name: `{name}` or `{name:preset}`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Quantity {
    pub name: &'static str,
    /// Whether it takes a preset argument.
    pub takes_preset: bool,
    /// Whether the step must fly a manoeuvre for it.
    pub needs_manoeuvre: bool,
    /// Whether the step must fly input sequences for it.
    pub needs_sequences: bool,
    /// Decimals shown.
    pub decimals: usize,
    pub meaning: &'static str,
}

/// Every quantity a reveal can name.
pub const QUANTITIES: [Quantity; 14] = [
    q(
        "peak_rate_rad_s",
        false,
        true,
        3,
        "the manoeuvre's peak rate about its axis, rad/s",
    ),
    q("peak_rate_deg_s", false, true, 1, "the same in deg/s"),
    q(
        "peak_cross_rate_rad_s",
        false,
        true,
        3,
        "the peak rate about the other two axes within 0.5 s of the input, rad/s",
    ),
    q(
        "peak_gyroscopic_n_m",
        false,
        true,
        4,
        "the peak gyroscopic moment of all rotors within 0.5 s of the input, N m",
    ),
    q(
        "preset_peak_rad_s",
        true,
        true,
        3,
        "the same manoeuvre's peak on a preset, from its own trim, rad/s",
    ),
    q(
        "ratio_to_preset",
        true,
        true,
        2,
        "the peak over a preset's peak",
    ),
    q(
        "lift_lost_n",
        false,
        false,
        3,
        "thrust that does not lift at hover, N",
    ),
    q("hover_power_w", false, false, 1, "shaft power at hover, W"),
    q(
        "untilted_hover_power_w",
        false,
        false,
        1,
        "the same vehicle untilted, W",
    ),
    q(
        "extra_power_w",
        false,
        false,
        1,
        "hover power the tilt costs, W",
    ),
    from_sequences(
        "sequence_peak_roll_rate_rad_s",
        3,
        "the peak |roll rate| while the step's input sequences flew, rad/s",
    ),
    from_sequences(
        "sequence_peak_pitch_rate_rad_s",
        3,
        "the peak |pitch rate| while the step's input sequences flew, rad/s",
    ),
    from_sequences(
        "sequence_peak_yaw_rate_rad_s",
        3,
        "the peak |yaw rate| while the step's input sequences flew, rad/s",
    ),
    q(
        "extra_power_pct",
        false,
        false,
        1,
        "the same in % of the untilted",
    ),
];

const fn q(
    name: &'static str,
    takes_preset: bool,
    needs_manoeuvre: bool,
    decimals: usize,
    meaning: &'static str,
) -> Quantity {
    Quantity {
        name,
        takes_preset,
        needs_manoeuvre,
        needs_sequences: false,
        decimals,
        meaning,
    }
}

/// A quantity from the input sequences just flown.
const fn from_sequences(name: &'static str, decimals: usize, meaning: &'static str) -> Quantity {
    Quantity {
        name,
        takes_preset: false,
        needs_manoeuvre: false,
        needs_sequences: true,
        decimals,
        meaning,
    }
}
