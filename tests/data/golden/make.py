# Writes tests/data/golden/*.json, the stored outputs that tests/reference/golden.rs compares with.
# Run from the repository root after `cargo build --release`, only for a deliberate change of results
# (say in the commit which results changed and why).
import json, subprocess, sys
B = './target/release/rollnoise'
track_set = {
  'default': [],
  'v100_l065': ['--set', 'speed_m_s=27.777777777777779', '--set', 'support.spacing_m=0.65'],
  'soft_pads_v200_viscous': ['--set', 'speed_m_s=55.55555555555556', '--set', 'support.pad_stiffness_n_m=1e8', '--set', 'damping.model=viscous'],
  'stiff_pads_v40_l08_rigid': ['--set', 'speed_m_s=11.11111111111111', '--set', 'support.pad_stiffness_n_m=2e9', '--set', 'support.spacing_m=0.8'],
}
extra = {'default': [], 'v100_l065': [], 'soft_pads_v200_viscous': ['--seed', '7'], 'stiff_pads_v40_l08_rigid': ['--rigid-wheel', '--duration-s', '0.5']}
for name, args in track_set.items():
    d = json.loads(subprocess.run([B, 'simulate', *args, *extra[name]], capture_output=True, check=True, text=True).stdout)
    keep = {k: v for k, v in d.items() if k.endswith('_db')}
    for k in ['mean_force_n', 'max_force_n', 'min_force_n', 'static_rail_deflection_m', 'contact_loss_fraction', 'contact_loss_fraction_smooth', 'noncausal_energy_fraction']:
        keep[k] = d[k]
    t = json.loads(subprocess.run([B, 'track', *args], capture_output=True, check=True, text=True).stdout)
    tk = {k: t[k] for k in ['frequency_hz', 'esd1_mean_m3_per_n2', 'esd1_midspan_m3_per_n2', 'esd1_sleeper_m3_per_n2', 'decay_rate_db_per_m', 'causal_receptance_mean_m_per_n', 'moving_receptance_mean_m_per_n', 'receptance_midspan_m_per_n', 'pinned_pinned_hz']}
    tk['moving_irf_midspan_m_per_n_s'] = t['moving_irf']['midspan_m_per_n_s']
    json.dump({'what': f'outputs of `rollnoise simulate/track` at {name}: commit af17260 with ESD1 in closed form per bay (before the rest of the speed work); the reference of tests/reference/golden.rs', 'simulate_args': args + extra[name], 'track_args': args, 'simulate': keep, 'track': tk}, open(f'tests/data/golden/{name}.json', 'w'), indent=0)
    print(name, d['lwa_time_db'], d['lwa_freq_db'], d['contact_loss_fraction'], d['grid'].get('steps_per_bay'))
