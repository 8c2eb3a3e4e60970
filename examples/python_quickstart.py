# The paper's loop from Python: simulate it, plot position and load pressure, identify a model
# from a multisine experiment on the same plant and print its poles.
import matplotlib

matplotlib.use("Agg")  # files, no display
import matplotlib.pyplot as plt
import numpy as np

import hydroservo as hs

# 1. The paper's closed loop (microcontroller PD, 39 mm step), and the same with a heavier load.
paper = hs.Scenario()  # or hs.Scenario.load("examples/paper_mcu.toml")
heavy = paper.with_overrides({"plant.mass_kg": 20})
runs = {"m = 9.19 kg (paper)": hs.simulate(paper), "m = 20 kg": hs.simulate(heavy)}
for label, r in runs.items():
    m = r.metrics
    print(f"{label}: rise {m['rise_time_s']:.4f} s, overshoot {m['overshoot_percent']:.2f} %, "
          f"{r.counters['steps']} solver steps")

# 2. Position and load pressure against time.
fig, (ax_x, ax_p) = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
for label, r in runs.items():
    ax_x.plot(r.t_s, r["position_m"] * 1e3, label=label)
    ax_p.plot(r.t_s, r["load_pressure_pa"] * 1e-6, label=label)
ax_x.plot(r.t_s, r["reference_m"] * 1e3, "k--", label="reference")
ax_x.set_ylabel("position (mm)")
ax_p.set_ylabel("load pressure (MPa)")
ax_p.set_xlabel("time (s)")
ax_x.legend()
fig.savefig("python_quickstart.png", dpi=100)
print("wrote python_quickstart.png")

# 3. An open-loop multisine experiment (1-6 Hz, 1 V) on the plant, and a model fitted to it
#    in the paper's structure: three poles, one of them the cylinder's integrator (eq. 11).
(record,) = hs.experiment(paper, signal="multisine", frequencies_hz=np.arange(1.0, 6.01, 0.5))
model = hs.identify(record.t_s, record["command_v"], record["position_m"], order=3, integrator=True)
print("model num:", model["num"], "den:", model["den"], f"fit {model['fit_percent']:.2f} %")
print("poles (rad/s):", np.array2string(model["poles"], precision=2))
