// The page's story, after the paper: the result tabs in order, each with a short introduction and
// its charts as [kind, chart name (wasm chartNames(kind)), title]. Kind "js" is drawn by the page.

export const TABS = [
  {
    id: "track",
    title: "1 Track",
    intro:
      "The rail on discrete supports, standing still. Mid-span and above a sleeper the receptance differs most " +
      "near the pinned–pinned frequency f_pp, where the rail rings between sleepers; the decay rate and ESD1 " +
      "say how far vibration travels along the rail and how much of it radiates.",
    charts: [["track", "receptance", "Track receptance"], ["track", "decay_rate", "Decay rate"], ["track", "esd1", "Energy spectral density ESD1"]],
  },
  {
    id: "moving",
    title: "2 Moving load",
    intro:
      "A load moving at speed v sees the supports pass at v/L. Its impulse response depends on where in the bay " +
      "it is; its receptance, seen from the moving contact, splits the pinned–pinned peak.",
    charts: [["track", "moving_irf", "Moving impulse response"], ["track", "moving_receptance", "Moving receptance"]],
  },
  {
    id: "wheel",
    title: "3 Wheel",
    intro:
      "The wheel at the contact: a rigid mass plus radial modes (indicative values: see where they come from, below), stationary " +
      "and rotating (modes split by ± the rotation frequency).",
    charts: [["wheel", "wheel_receptance", "Wheel receptance"], ["wheel", "wheel_irf", "Wheel impulse response"]],
  },
  {
    id: "force",
    title: "4 Contact force",
    intro:
      "Wheel and rail coupled through the Hertz spring, rolling over roughness and over the varying stiffness of " +
      "the track: the force in the time domain, and where it departs from the frequency-domain models.",
    charts: [["simulation", "force_spectrum", "Contact force spectrum"], ["simulation", "force_models", "Contact force: models (a)–(d)"], ["simulation", "force_time", "Contact force in time"], ["js", "fig7", "Roughness comparison (Fig. 7)"]],
  },
  {
    id: "vibration",
    title: "5 Vibration",
    intro: "Rail and wheel velocity under the contact, time domain against the frequency-domain model.",
    charts: [["simulation", "vibration", "Rail and wheel vibration"]],
  },
  {
    id: "sound",
    title: "6 Sound power",
    intro: "The rail's and the sleepers' sound power per wheel from the contact force, the track's vibration and the radiation efficiencies; A-weighted totals and the train's pass-by level below.",
    charts: [["simulation", "sound_power", "Rail sound power"], ["simulation", "sound_components", "Rail and sleepers"]],
    tables: true,
  },
  {
    id: "rolling",
    title: "Animation",
    intro:
      "The wheel rolling over the sleepers, slowed down. Above a sleeper the track is stiffest and the rail " +
      "deflects least; at mid-span it gives most. The wheel rides over that varying stiffness at v/L, and the " +
      "contact force follows: that is the parametric excitation, even on a smooth rail.",
    charts: [],
    animation: true,
  },
  { id: "sweep", title: "Sweep", intro: "", charts: [], sweep: true },
];

/** Where a chart goes that the wasm's chartNames(kind) lists but TABS does not. */
export const UNPLACED_TAB = { track: "moving", wheel: "wheel", simulation: "vibration" };
