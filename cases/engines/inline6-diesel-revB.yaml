# tvcert engine definition — six-cylinder in-line four-stroke diesel with flywheel (engine/2),
# REVISION B: the worked example of a design change for `tvcert diff` (make inline6-diff-demo).
#
# What revision B changes, and nothing else: the flywheel's inertia, 2.0750 -> 1.6600 kg m^2 (-20 %),
# as a lighter flywheel would give (an illustrative change of this example, not a variant the paper
# describes: the paper's engine is revision A, cases/engines/inline6-diesel.yaml).  A lighter
# flywheel raises the fundamental torsional frequency a little (the crank's six throws swing
# against it), so the order-6 and order-9 resonances move up in speed.
#
# Source of the mass-elastic model, the cranktrain and the damping: A. S. Mendes, P. S. Meirelles,
# D. E. Zampieri, "Analysis of torsional vibration in internal combustion engines: modelling and
# experimental validation", Proc. IMechE Part K: J. Multi-body Dynamics 222 (2008) 155-178,
# doi:10.1243/14644193JMBD126 (its Fig. 4 lumped model), as collected in
# /work/shared/reference/inline6-diesel/README.md.  In this file the tag !paper means that paper
# (the `reference:` key below), not the Saito-450 paper of the engine/1 files.  The two CSV files
# next to this file (inline6-diesel/) are the cylinder-pressure curve and the peak pressure against
# speed digitised from the same paper (the digitisation published with the MIT-licensed
# openTorsion project's example), copied unchanged.
#   !paper       the value as the paper gives it (the README's table and text)
#   !assumption  not in the paper; the reason is given
# Units are in the key names: _kg_m2 kg m^2, _nm_per_rad N m/rad, _nm_s_per_rad N m s/rad, _mm,
# _kg, _deg, _pa.  Angles are crank angles.
tvcert: engine/2
name: In-line six diesel + flywheel (Mendes et al. 2008)
revision: B
reference: >-
  A. S. Mendes, P. S. Meirelles, D. E. Zampieri, Analysis of torsional vibration in internal
  combustion engines: modelling and experimental validation, Proc. IMechE Part K 222 (2008)
  155-178, doi:10.1243/14644193JMBD126, Fig. 4
description: >-
  The first engine that is not the paper's radial: a nine-node lumped shaft line (pulley, gear
  train, six throws, flywheel) with in-line slider-crank throws excited by the measured
  cylinder-pressure curve at full load.  Revision B: the flywheel's inertia lowered from 2.0750 to
  1.6600 kg m^2 (a lighter flywheel, -20 %; illustrative, not from the paper), every other value
  as revision A.
cycle: !paper four-stroke

shaft_line:
  # the crankshaft's speed is the reference of every referred quantity (no gear stage here)
  reference_node: cylinder 1
  # [paper, Fig. 4] node inertias, front to flywheel.  A throw's inertia is the published constant
  # equivalent (rotating parts plus the mean share of the reciprocating parts): the loader keeps it
  # as the node's mean and splits it into I_rot = I_node - m <s'^2> (constant) and m s'(theta)^2
  # (varying, from the slider-crank below), so that the mean over a revolution is exactly the value
  # here.  For these throws m <s'^2> = 2.521 kg x 2.41413e-3 m^2 = 0.006086 kg m^2 (<s'^2> =
  # r^2 (1/2 + lambda^2/8 + ...), lambda = 68.5/207), so I_rot = 0.040614 (cylinders 1, 3, 4),
  # 0.026614 (2, 5) and 0.042614 kg m^2 (6), and I(theta) spans I_rot .. I_rot + 0.01313 kg m^2
  # (`tvcert check` prints the split)
  nodes:
    - !paper {name: pulley, inertia_kg_m2: 0.0170}
    - !paper {name: gear train, inertia_kg_m2: 0.0090}
    - !paper {name: cylinder 1, inertia_kg_m2: 0.0467}
    - !paper {name: cylinder 2, inertia_kg_m2: 0.0327}
    - !paper {name: cylinder 3, inertia_kg_m2: 0.0467}
    - !paper {name: cylinder 4, inertia_kg_m2: 0.0467}
    - !paper {name: cylinder 5, inertia_kg_m2: 0.0327}
    - !paper {name: cylinder 6, inertia_kg_m2: 0.0487}
    # [assumption: revision B's change, illustrative] a lighter flywheel: 2.0750 -> 1.6600 kg m^2
    - !assumption {name: flywheel, inertia_kg_m2: 1.6600}
  # [paper, Fig. 4] shaft stiffnesses between consecutive nodes
  elements:
    - !paper {name: pulley - gear train, kind: shaft, from: pulley, to: gear train, stiffness_nm_per_rad: 1.106e6}
    - !paper {name: gear train - cylinder 1, kind: shaft, from: gear train, to: cylinder 1, stiffness_nm_per_rad: 1.631e6}
    - !paper {name: cylinder 1 - cylinder 2, kind: shaft, from: cylinder 1, to: cylinder 2, stiffness_nm_per_rad: 1.253e6}
    - !paper {name: cylinder 2 - cylinder 3, kind: shaft, from: cylinder 2, to: cylinder 3, stiffness_nm_per_rad: 1.253e6}
    - !paper {name: cylinder 3 - cylinder 4, kind: shaft, from: cylinder 3, to: cylinder 4, stiffness_nm_per_rad: 1.678e6}
    - !paper {name: cylinder 4 - cylinder 5, kind: shaft, from: cylinder 4, to: cylinder 5, stiffness_nm_per_rad: 1.253e6}
    - !paper {name: cylinder 5 - cylinder 6, kind: shaft, from: cylinder 5, to: cylinder 6, stiffness_nm_per_rad: 1.253e6}
    - !paper {name: cylinder 6 - flywheel, kind: shaft, from: cylinder 6, to: flywheel, stiffness_nm_per_rad: 1.976e6}

# [paper] bore 105 mm, stroke 137 mm (crank radius 68.5 mm), rod 207 mm centre to centre, no pin
# offset, reciprocating mass (piston, pin, rings, small-end share of the rod) 2.521 kg per cylinder
cranktrain:
  bore_mm: !paper 105.0
  crank_radius_mm: !paper 68.5
  rod_length_mm: !paper 207.0
  pin_offset_mm: !paper 0.0
  reciprocating_mass_kg: !paper 2.521

# [paper] even firing every 120 deg: cylinder 1 fires at 0, 5 at 120, 3 at 240, 6 at 360, 2 at 480,
# 4 at 600 deg (pistons 1 and 6 at TDC at 0 deg, 2 and 5 at 120, 3 and 4 at 240)
throws:
  - !paper {node: cylinder 1, firing_angle_deg: 0}
  - !paper {node: cylinder 2, firing_angle_deg: 480}
  - !paper {node: cylinder 3, firing_angle_deg: 240}
  - !paper {node: cylinder 4, firing_angle_deg: 600}
  - !paper {node: cylinder 5, firing_angle_deg: 120}
  - !paper {node: cylinder 6, firing_angle_deg: 360}
firing_order: !paper [1, 5, 3, 6, 2, 4]

pressure:
  # [paper] absolute cylinder pressure, MPa, over 0-720 deg with the firing TDC at 360 deg (its
  # peak 15.2 MPa); interpolated linearly between the digitised points (models/slider.h says why)
  curve: !paper inline6-diesel/pressure-curve.csv
  firing_tdc_deg: !paper 360.0
  # [paper] peak pressure against speed, 1000-2550 rev/min: at speed n the whole curve is scaled so
  # that its peak equals this table at n (linear in speed; outside the table an error)
  peak_pressure: !paper inline6-diesel/peak-pressure.csv
  # [assumption] the crankcase at ambient pressure: the piston is loaded by p - p_crankcase (the
  # curve is absolute; leaving this out would add a 0.1 MPa pressure on the underside's account)
  crankcase_pressure_pa: !assumption 101325.0

excitation:
  # [paper] orders 1/2 to 12 are the range of interest
  max_order: !paper 12
  # [assumption] FFT samples of the torque per 720 deg cycle (0.09 deg: the finest digitised step
  # of the curve is about 1.2 deg); orders up to 12 need only 49
  samples_per_cycle: !assumption 8192

damping:
  # [paper] an absolute viscous damper of 2 N m s/rad at each of the six throws
  absolute:
    - !paper {nodes: [cylinder 1, cylinder 2, cylinder 3, cylinder 4, cylinder 5, cylinder 6], c_nm_s_per_rad: 2.0}
  # [paper] material damping of the shafts, loss factor 0.035 (c = 0.035 k / omega at each order's
  # frequency)
  relative:
    - !paper {elements: [pulley - gear train, gear train - cylinder 1, cylinder 1 - cylinder 2, cylinder 2 - cylinder 3, cylinder 3 - cylinder 4, cylinder 4 - cylinder 5, cylinder 5 - cylinder 6, cylinder 6 - flywheel], loss_factor: 0.035}

# [assumption] the load of a time-domain case (`tvcert simulate --rpm N`): the paper's engine runs
# on a test bench; a propeller-like law Q = a w^2 at the flywheel, with a set per case so that the
# mean load balances the mean gas torque at the requested speed (as a dynamometer holds a speed).
# The frequency-domain `harmonic` has no load (a torque steady at the mean speed does not vibrate).
load: !assumption {node: flywheel, law: quadratic}
