// scratch (not committed): dump validate case `i` of run `seed` at SNR `snr` as WAV + JSON.
// args: seed index snr out.wav [clean] [outputs]
use gearscope::diagnose::{draw_case, GeometryPool};
use gearscope::io::{write_wav, WavSampleFormat};
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let seed: u64 = a[1].parse().unwrap();
    let i: usize = a[2].parse().unwrap();
    let snr: f64 = a[3].parse().unwrap();
    let out = &a[4];
    let (mut cfg, truth) = draw_case(seed, i, (snr, snr), &GeometryPool::Mixed).unwrap();
    if a.len() > 5 { cfg.snr_db = None; }
    if a.len() > 6 { cfg.outputs = a[6].split(',').map(|s| s.to_string()).collect(); }
    if let Ok(t) = std::env::var("TORQUE") { cfg.torque_nm = t.parse().unwrap(); }
    if let Ok(t) = std::env::var("DUR") { cfg.duration_s = t.parse().unwrap(); }
    eprintln!("fs {} dur {} torque {} {:?}", cfg.fs, cfg.duration_s, cfg.torque_nm, truth);
    let sim = gearscope::sim::simulate(&cfg, &mut |_| {}).unwrap();
    let cols: Vec<&[f64]> = sim.channels.iter().map(|c| c.as_slice()).collect();
    write_wav(std::path::Path::new(out), &cols, cfg.fs, WavSampleFormat::Float32).unwrap();
    std::fs::write(out.replace(".wav", ".json"), serde_json::to_vec_pretty(&sim.truth).unwrap()).unwrap();
}
