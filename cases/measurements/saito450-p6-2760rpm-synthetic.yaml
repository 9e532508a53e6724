# capture sidecar (see pipeline/encoder.h)
tvcert: capture/1
format: csv
sample_rate_hz: 100000
adc: {min_v: 0, max_v: 5, bits: 16, coding: signed}
teeth: 64
synthetic: true
engine: "Saito FA-450R3D + SOLO 24in propeller"
pitch_in: 6
nominal_rpm: 2760
notes: "speed history: analytic, omega(theta) = 289.027 rad/s (2760 rev/min) + 5.4 cos(1.5 theta + 20 deg) + 1 cos(1 theta + 75 deg) + 0.8 cos(2 theta + 140 deg) + 0.6 cos(3 theta + -30 deg) + 0.3 cos(0.5 theta + 10 deg) + 0.25 cos(4.5 theta + 60 deg) + resonance 925 Hz (order 20.109 at this speed), 0.3 rad/s at resonance, zeta 0.03, on the half orders within +-3; synthetic capture (tvcert encsyn): 64 teeth, 100000 Hz, ADC 0..5 V 16 bit; pulse 0.25 V + 4.5 V/sqrt(1+(f_tooth/6000 Hz)^2), tanh edges 10-90 % = 0.25 pitch, 50 % duty, tooth 0 at +0.5 pitch; noise 0.002 V RMS Gaussian; tooth pitch error +-0.1 % uniform; seed 2760 (gsl mt19937); stand-in for a rig capture at the paper's test speed 2760 rev/min (Sec. 5, Figs. 20-23), 6 in pitch; throttle not modelled (analytic history); to be regenerated from tvcert simulate traces with --synthesize; made by: tvcert encoder --synthesize-analytic --rpm 2760 --order 1.5=5.4@20 --order 1=1.0@75 --order 2=0.8@140 --order 3=0.6@-30 --order 0.5=0.3@10 --order 4.5=0.25@60 --resonance 925 --resonance-amp 0.30 --duration 0.4 --pitch-error 0.1 --seed 2760 --pitch 6 --engine 'Saito FA-450R3D + SOLO 24in propeller' --notes 'stand-in for a rig capture at the paper'\\''s test speed 2760 rev/min (Sec. 5, Figs. 20-23), 6 in pitch; throttle not modelled (analytic history); to be regenerated from tvcert simulate traces with --synthesize' -o cases/measurements/saito450-p6-2760rpm-synthetic.csv"
