"""NTHMP benchmark 5: a solitary wave over a composite beach against a vertical wall (CHL 1995), on the flume
of cases/_flume.py, or a user's own site and wave.

Geometry: the lab's bed (reference/data/nthmp/bp5_geometry.csv: flat, then 1:53, 1:150, 1:13 to the wall at
x = 23.23 m, still water z = 0.218 m) unless ``bathymetry`` (CSV x,z [m]; last x = the end wall) and
``water_level`` are given.  The end wall stands ``wall_height`` above the still water (default the larger of 3
depths at the wave maker and WALL_WAVES = 12 wave heights: BP5 B's jet climbs 8 of them).  Wave: the paddle trajectory of the lab's case A (H/d = 0.039) or B (0.264), or
the user's ``paddle`` file (CSV t,x: the face's absolute position on the file's clock) for ``case=custom``.
The run starts at the file's first row (or sooner, the paddle at rest at its first x, where it moves within
STILL_TIME = 1 s of that row: the gauges are zeroed on the still water before it moves, below) and ends at
``t_end`` on that clock (0: the paddle's start plus 1.1 x the long-wave travel time to the wall and back
past the first gauge seaward of the slopes).

Or (``wave_maker=solitary``) a piston at the bed's first x makes a solitary wave ``wave_height`` [m] high in
the still water there (H/d in (0, 0.8]; cases/_flume.GoringPaddle, solitary-beach's generation=piston), at
rest for STILL_TIME, its clock 0 where it starts.  The face moves with the depth-averaged speed of the wave
(Goring 1978) of ``piston_wave``: Rayleigh's (Guizien & Barthelemy 2002, the default), Goring's own Boussinesq
wave, or Grimshaw's third order (reference/solitary.piston_wave).  On 4 m of flat bed 0.2 m deep, H/d = 0.2,
dx = 0.02: the crests at 1-3 m stand +1.3 to +1.7 % over H and pass 10 / 19 / 28 ms ahead of the theory's
t0 + x / c (SPH's crest 1.5 % fast); the wall's run-up reads 2.1 % under Su & Mirie's (1980) third-order theory
(reference/solitary.wall_runup_su_mirie; 2026-12-24 session 22, tests/test_flume.py).  Goring's Boussinesq
piston read crests within 1.2 %, on time within 3 ms, and run-up 5.4 / 3.7 / 2.6 % under the theory at
dx = 0.02 / 0.0133 / 0.01 (session 21), but a high wave lost height while it formed: at H/d = 0.5 its crests
fell from 0.981 H at 1 m to 0.897 H at 5 m, where Rayleigh's stayed within 2 % of H (parabola vertices;
benchmarks/results/piston_waves.csv, README "Wave flume").

Or (``wave_maker=record``) a piston sends a free-surface record: the lab's incident gauge G4 of case A or B
(the NTHMP's way to run BP5, and the shallow-water reference's here), or the user's ``record`` (CSV t,eta)
taken at ``record_x`` (a gauge, or an offshore model's output point: SPH nested in a regional model).  The
piston's rest face stands at record_x and moves by Goring's relation with the record in place of the sech^2
profile (cases/_flume.RecordPiston): for a solitary wave its stroke is Goring's within 3.4e-6 at the lab's
20 Hz.  A record with a column u (the depth-averaged velocity there, as an offshore model writes it) moves
the face at that velocity instead, and ``record=sgn`` takes eta and u at record_x from the dispersive
reference (:func:`sgn_record`) run from the lab's G4 of case A or B: SPH nested in a Serre-Green-Naghdi
model, which carries the wave over the 64 d of flat and the gentle slopes within 5 % of the lab's crests
at a few seconds' cost, so that SPH computes only the last metres where the wave breaks and climbs the
wall (lab gauges behind the piston are not written).  The record is cut to still water after ``record_until`` (0: its highest crest plus the long-wave
travel time to the wall; later a measured record holds the wall's reflection); the run starts 1 s before the
record first leaves still water (|eta| over 1 % of its largest; cases/_flume.record_start: the lab's G4
reads 0 for 3-4 s, a quarter of a run) or at its first row, at least STILL_TIME before its 5 % front (a
record wet from its first row rises from still water over that time), its clock the record's; the flume
begins at record_x (the lab's: 9.2 m instead of 23.4 m, 40 % of the particles); G4A..G4C, behind the piston,
are not written.  What it removes is the 64 d of flat bed from the paddle to G4, over which the
paddle-driven wave arrives 9-25 % low and 0.25-0.3 s early at the CPU spacings (the table below); what stays
is SPH's shoaling on the slopes and the jet at the wall (figures in the section "Driven from G4" below).

Gauges: the lab's G4A, G4B, G4C (the incident gauge's position in cases A, B, C), G5..G10, or the user's
``gauges`` (comma-separated x [m], columns x_<value>); each the free-surface elevation above still water
from the colour-function level set (cases/_flume.surface_elevation), and ``wall``, the waterline at the wall
face (the top of the sheet climbing it, within 2 dx of it: a drop that leaves the sheet by more than the
kernel support does not count, cases/_flume.wall_runup; NaN while no water is there; ``wall_top_max``, the
highest fluid there, drops too, as read until 2026-12-20 session 10).  Each is
zeroed on its own still water, as a lab's gauges are (``gauge_zero=still``, :func:`zero_gauges`): its mean
reading over the last 0.5 s before the wave maker's first move (``gauge_zero=nominal``: above the nominal
level).  SPH's still water sinks 0.15-0.25 dx in its first 0.5 s (the lattice packs down, the first row
nearer the bed), 2-5 % of BP5's crests at the CPU spacings.  Where a user's bed reaches the still-water
level before the wall, the wet contact line on that beach is tracked too (``beach_runup_max`` [m], from its
rest position, as in solitary-beach).  Where it rises above the sea to a crest with lower ground behind it
(a sea wall or dike, dry land or a polder below the sea behind, or land level with the top running on to the
end wall, all of it then behind the top's seaward edge; cases/_flume.sea_wall: the highest vertex),
the water that passes the crest is counted as tsunami-bowl counts it (each particle once, with its volume at
rest): ``overtopping.csv`` (t, overtopped_volume and landed_volume [m^2 per metre of crest], discharge
[m^2/s]) and metrics ``overtopped_volume``, ``landed_volume`` (behind the crest's top at the end),
``overtopping_discharge_max``, ``crest_x``, ``crest_z``, and ``crest_runup_max`` [m above still water]: the
highest water on the crest's seaward face (from the kernel support seaward of the still-water shoreline)
or on its top (the highest fluid, as tsunami-bowl reads its barrier; about 0 at rest; it reads any face, where ``beach_runup_max``, the contact line, now read up
to the crest, reads a sloping face only: on a near-vertical one it stays at 0 while the water overtops,
2026-12-21 session 11) (tests/test_flume.py: a dike 0.02 m above 0.2 m of water takes 34 % of what a 0.2 m
paddle push displaced, one 0.25 m above it none, at dx = 0.025).

Metrics: ``wall_runup_max`` [m] (the sheet's maximum, read ten times per output interval between the outputs
too, :data:`WATCH_PER_OUTPUT`, at ``wall_runup_time`` on the clock; ``wall_runup_max_at_outputs`` the outputs'
alone: a jet's top rises 2-3 m/s, and at the lab's 0.05 s the outputs read it up to 2 % low, BP5 B nested at
dx = 5 mm, 2026-12-21 session 18), ``wall_sheet_top_thickness_over_dx`` (the water against the wall over the
sheet's top 4 dx, in spacings, in the state of the output that read the highest run-up; that state's water by
height in ``wall_film.csv``, columns z [m above still water], thickness [m], thickness_over_dx; from
cases/_flume.wall_film; under 2 a warning says the sheet is one stretching column there, its reading ended by
a gap the spacing does not resolve: BP5 B nested at G8, 2026-12-22 session 19, at 2 cm 1.6, at 5 mm 0.76, see
"the film at the wall" below), ``gauge_peak_<name>`` [m], ``gauge_rest_<name>`` and ``wall_rest`` [m] (the
reading on the settled still water, subtracted with gauge_zero=still: the surface's sinking, and the
reader's offset where the water is shallow for the spacing, see :func:`shallow_gauges`, which also warns
before the run; after it, cases/_flume.fast_flow warns when c0 was under 10 x the fastest particle: at
dx = 0.04 (quick) that is the still water by the wall, 1-3 spacings deep on the 1:13 slope, throwing
particles down the slope at 1.8-2.6 m/s as it settles, 1.3 s into the run before any wave is there,
2026-12-21; at dx = 0.005, the jet at the wall, c0 7.1 x it),
and for A and B against the lab records
(reference/data/nthmp/bp5_gauges_*.csv, bp5_runup.csv): ``runup_rel_error`` (|R_sph - R_lab| / R_lab),
``gauge_peak_rel_error_mean`` (mean over G5..G10 of |peak_sph - peak_lab| / peak_lab; where the lab's
crest is clipped, cases/_flume.clipped_crest, the shortfall max(0, clip - peak_sph) / clip, and
``gauge_lab_clipped_<name>`` [m] and ``gauge_peak_over_clip_<name>`` are written (case B's G10);
``gauge_peak_rel_error_mean_unclipped``: the mean over the unclipped gauges) and
``gauge_arrival_error_max`` [s] (largest |t_peak_sph - t_peak_lab| over G5..G10; from a clipped crest's
plateau, 0 inside it) and ``gauge_arrival_shift_mean``
[s] (mean t_peak_sph - t_peak_lab: negative when SPH is early), and the same four for the shallow-water
reference run from the lab's incident gauge (``nswe_*``, :func:`nswe_comparison`), each peak the record's first crest
(cases/_flume.first_peak: the incident wave's; until 2026-12-15 session 3 the record's maximum, which at G9
and G10 can be the crest reflected from the wall), over the common time window.  c0 = c_factor sqrt(g d) (1 + H/d), H/d the lab's measured wave (custom: the long-wave
piston height of the file's fastest stroke, :func:`piston_height`; until 2026-12-18 the linear U d / sqrt(g d)).

Walls are free-slip by default (``wall_slip``; cases/_flume's docstring: the no-slip walls' artificial
viscosity is a bed friction a thousand times water's, and BP5's shallow water lies within the kernel
support of the bed for most of its way).  Measured 2026-12-15, case B, 1 thread:
  * dx = 0.04 (quick, to the run-up), 4386 particles, 26483 steps, 198 s of wall time under load: wall
    run-up 0.083 m (no-slip 0.048; lab 0.457), gauge peaks 0.37 low on average (no-slip 0.65), peak
    arrival within 0.85 s (no-slip 1.1);
  * dx = 0.03 (default), 7226 particles, 46753 steps, 260 s of CPU: 0.080 m, 0.31 (G10, the last gauge
    before the wall, within 2 %), 0.9 s.
The bed shear (``bed_friction``, solitary-beach's Cf = 0.005; sph/terms/bed_friction.py) stays off here
(Cf = 0): it moves BP5 less than one run's spread.  Measured 2026-12-21 session 12 (driven from G4, to the
wall, 2 threads): wall run-up 0.1669 / 0.2055 m at dx = 0.02 / 0.015 against 0.1690 / 0.2075 without it,
gauge peaks 0.123 / 0.089 low against 0.116 / 0.081, arrival 0.10 s at both (benchmarks/results/
flume_convergence.csv, rows "Cf = 0.005").
The wall run-up is what misses: the lab's 0.46 m is a jet of about 3 m/s from a bore ten times lower,
where the water at the wall is 1.5 particles deep and SPH moves at 0.65 m/s.  Without the wall
repulsion (off in solitary-beach) the quick run reads the same (0.082 m, 0.365, 0.8 s): it stays on here.

Why the run-up is 5x low and the arrival early (2026-12-15 session 3; case B to the run-up, stop=wall, the
lab comparison on each record's first crest, 1 thread on a loaded 2-core machine, CPU seconds):

  dx [m]  h/dx  particles  steps   CPU    wall run-up  peak error  arrival max  mean shift  G4 (lab 0.056 m)
  0.03    1.5    7226      46753*  260*   0.080 m      0.32        0.90 s       -0.73 s     0.042 m, -0.65 s
  0.02    1.5   14971      52799   641    0.095 m      0.32        0.60 s       -0.57 s     0.045 m, -0.55 s
  0.03    2.0    8072      26447   216    0.115 m      0.25        0.45 s       -0.30 s     0.047 m, -0.30 s
  0.02    2.0   16233      39817   656    0.141 m      0.13        0.55 s       -0.42 s     0.051 m, -0.30 s
  0.015   2.0   27181      52983   910**  0.156 m      0.16        0.50 s       -0.35 s     0.053 m, -0.25 s
  0.04    1.5    4386      26483    59    0.083 m      0.38        0.90 s       -0.71 s     0.035 m, -0.75 s
  (* session 2's run to the reflection, t = 285.9 s, read to the same end as the others, t = 279 s;
   ** 2026-12-20, wall seconds on 2 threads of a quiet Intel Xeon)

  * not the readers: the first-crest picker changes G9 only (the maximum there was the reflected crest);
    the clocks agree (the paddle face follows the file; a crest leaving the paddle at its peak speed,
    261.25 s, reaches G4 at 269.8 s at sqrt(g (d + H)): the lab's 270.0 s); the wall reader reads the
    highest fluid at the face (the highest fluid within 0.5 m of the wall stands at most 3 mm above the
    face's top particle), and the wave does reach the wall (run-up 1.5-2.2 x the first crest at G10);
  * the wave is 9-25 % low already at G4 (14 m, 64 d of travel over the flat; dx = 0.02-0.03) and early there; it then
    shoals little (the lab's crest grows from 0.053 m at G5 to 0.080 m at G9, SPH's stays at 0.04-0.05 m
    at h = 1.5 dx and grows 0.053 -> 0.058 m at dx = 0.02, h = 2 dx), so G7..G9 read 0.5-0.8 of the lab; at the wall 0.047 m of water is 1.6 (dx = 0.03) to 2.4 (0.02)
    particles deep, and no jet forms;
  * at h = 1.5 dx the crest runs 4 % faster than sqrt(g (d + H)) on a flat bed at d/dx = 7.5 and 15
    (cases/_flume, benchmarks/flume_decay.py), at h = 2 dx within 0.6 %: hence the default h/dx = 2 here,
    which helps all three metrics at the cost of dx = 0.03 (216 s), while dx = 0.02 at 1.5 (641 s) gains
    little (the quick configuration, dx = 0.04, keeps h = 1.5 dx: see :meth:`Config.quick`);
  * session 2's dx = 0.02 reading (peaks 66 % low) was the still water a row short (cases/_flume.fluid_lattice).
At h = 2 dx the gauge peaks improve (error 0.31 / 0.25 / 0.13 at dx = 0.04 / 0.03 / 0.02, then 0.16 at
0.015, where G5 and G6 come within 1-3 % but G9's first crest reads lower), the arrival does not
(0.3-0.45 s early at every spacing: the lead is set on the flat, 0.30 s at G4), and the run-up grows slowly (0.109 / 0.115 / 0.141 / 0.156 m; at h = 1.5 dx 0.080 -> 0.095 m
from dx = 0.03 to 0.02): the trend does not reach the lab's 0.46 m, and these runs do not say which
spacing the jet at the wall needs; the first check is a GPU run with the bore and the wall's
water resolved (dx = 5 mm: H/dx = 12, the water at the wall 9 particles deep; about 2e5 particles and
1.6e5 steps, 3e10 particle-steps, some 10 h of one CPU core: python -m sph run composite-beach
--backend cuda --set case=B --set dx=0.005 --set stop=wall).  dx = 0.015 at h = 2 dx (2026-12-20:
python -m sph run composite-beach --set case=B --set dx=0.015 --set stop=wall, 910 s on 2 threads): run-up
0.156 m, G5 and G6 within 1.2 % and 3.3 % of the lab, G7..G9 still 18-35 % low (G9's first crest 0.052 m
against 0.080 m), every crest 0.25-0.5 s early.  The run-up over dx = 0.03 / 0.02 / 0.015 (0.115 / 0.141 /
0.156 m) grows by about 2.6-3 m per metre of spacing removed, first order: extrapolated to dx -> 0 about
0.2 m, under half the lab's 0.46 m, and above the shallow-water reference's 0.087 m (the hydrostatic
model has no dispersion; SPH's wave shoals some).  A run of the code before the bottom-row fix at
dx = 0.015, h = 1.5 dx (24478 particles, 70303 steps) read the peaks 59 % low with the water fallen 8 mm
before the wave, as session 2's dx = 0.02.

Driven from G4 with the still water in bed-fitted columns (``water_layout=bed-fitted``, the default since
2026-12-24 session 23; case B to the run-up, stop=wall, gauges zeroed on the settled still water, the run from
1 s before G4's wave, 1 thread beside one or two other runs; benchmarks/flume_convergence.py run bp5 --dx DX):

  dx [m]  particles  steps   wall s  wall run-up  peak error  G5..G9 only  arrival max  mean shift  G5 / G7 / G9 / G10 crest [m]
  0.03     3006      13965     81    0.148 m      0.119       0.142        0.15 s       -0.09 s     0.0584 / 0.0599 / 0.0618 / 0.0712
  0.02     5795      20974     99    0.158 m      0.087       0.104        0.20 s       -0.09 s     0.0583 / 0.0639 / 0.0692 / 0.0749
  0.015    9456      27953    285    0.204 m      0.062       0.074        0.20 s       -0.09 s     0.0581 / 0.0651 / 0.0708 / 0.0908
  0.01    18758      42008    886    0.273 m      0.061       0.074        0.15 s       -0.09 s     0.0578 / 0.0634 / 0.0763 / 0.0915
  0.0075+ 31129      56030    935    0.286 m      0.054       0.064        0.15 s       -0.07 s     0.0575 / 0.0651 / 0.0793 / 0.0940
  lab                                0.457 m                                                       0.0530 / 0.0704 / 0.0799 / >= 0.0533

  (+ 2 threads, alone on the machine.)  The lattice's still water (the table below) fell into the dz/2 gap it left over the slopes, 3.5 mm of
  level over the flume at dx = 0.02, and the hollow ran off the beach while the wave came in.  Laid out in
  fitted columns, the gauges read +0.2 to +1.2 mm on the still water, and the peaks come nearer the lab at
  every spacing (0.183 -> 0.119, 0.111 -> 0.087, 0.083 -> 0.062, 0.068 -> 0.061 at 3 / 2 / 1.5 / 1 cm): the
  10 % peak target is met from 2 cm down, where it needed 1 cm.  The crests run 0.09 s early on average (the
  lattice's 0.06 s) and the worst arrival reads 0.20 s at 2 and 1.5 cm, at the target's edge.  The run-up
  moves by -13..+17 % (0.126 -> 0.148, 0.153 -> 0.158, 0.184 -> 0.204, 0.258 -> 0.273 m; at 7.5 mm 0.286 m between the
  lattice's two histories, 0.304 / 0.370 m), still far under the
  lab's 0.457 m at these spacings.  The still water's history no longer moves it: at 1.5 cm from 4.35 s of still
  water (t_start 265.05 s; 228 s on 1 thread) the run-up reads 0.2052 m against 0.2037 m, the peaks 0.065
  against 0.062, arrival 0.20 s at both, where the lattice's two histories read 0.186 / 0.207 m (the * rows below).

Driven from G4 (``wave_maker=record``; 2026-12-20 session 9, case B to the run-up, stop=wall, each record's
first crest, gauges zeroed on the settled still water, the run from 1 s before G4's wave; wall seconds on 1
thread beside a 2-thread run unless marked; python -m sph run composite-beach --set wave_maker=record --set
stop=wall --set dx=DX).  Peaks and arrivals as read since session 10 (2026-12-20), the lab's clipped G10 a
lower bound (below):

  dx [m]  particles  steps   wall s  wall run-up  peak error  G5..G9 only  arrival max  mean shift  G5 / G7 / G9 / G10 crest [m]
  0.03     2865      13903     80    0.126 m      0.178       0.214        0.15 s       -0.06 s     0.0536 / 0.0473 / 0.0565 / 0.0605
  0.03*    2865      18255     60    0.122 m      0.232       0.259        0.30 s       -0.11 s
  0.02     5580      20891    193    0.169 m      0.116       0.139        0.15 s       -0.09 s     0.0556 / 0.0565 / 0.0578 / 0.0552
  0.02*    5580      27421    111    0.176 m      0.134       0.161        0.10 s       -0.03 s
  0.015    9188      27873    458    0.207 m      0.081       0.097        0.10 s       -0.06 s     0.0556 / 0.0642 / 0.0658 / 0.0643
  0.015*   9188      36561    270    0.186 m      0.102       0.122        0.05 s       -0.02 s
  0.01    18324      41854   1127    0.258 m      0.068       0.082        0.15 s       -0.06 s     0.0557 / 0.0637 / 0.0703 / 0.0762
  0.01*   18324      54913    756    0.296 m      0.060       0.072        0.10 s       -0.03 s
  0.0075* 30521      73348   1943    0.370 m      0.052       0.063        0.10 s       -0.05 s     0.0589 / 0.0646 / 0.0746 / 0.0784
  0.0075+ 30521      55911   2299    0.304 m      0.062       0.074        0.10 s       -0.06 s     0.0568 / 0.0636 / 0.0719 / 0.0770
  0.006++ 45802      69902   6344    0.359 m      0.046       0.055        0.15 s
  0.005** 65415      84066   7236    0.519 m      0.035       0.042        0.10 s       -0.05 s     0.0567 / 0.0660 / 0.0808 / 0.0799
  lab                                0.457 m                                                       0.0530 / 0.0704 / 0.0799 / >= 0.0533
  (* 2026-12-20, from the record's first row, 4.35 s of still water before the wave, 2 threads beside other
  runs; its gauges zeroed afterwards the same way; + session 10, 1 thread beside another run; ** 2 threads,
  partly beside other runs; c0 7.1 x the jet's 2.6 m/s, under the 10 x rule; ++ 2026-12-21 session 11, 1 thread
  beside 1-3 other runs, c0 8.9 x the fastest particle's 2.07 m/s: between the two 7.5 mm runs, not on the
  way from 7.5 to 5 mm)

  * the lab's G10 was clipped: it holds 0.0533 m (0.175 ft) flat for 4 samples on the incident crest and
    for 7 on the reflected one 0.75 s later, entered and left in steps of 8-12 mm, where every other
    gauge's crest is a single sample (cases/_flume.clipped_crest).  Its crest is a lower bound, so G10's
    error is SPH's shortfall below 0.0533 m (``gauge_peak_over_clip_G10`` gives SPH's crest over it) and
    its arrival error the time outside the plateau (275.75-275.9 s); ``gauge_peak_rel_error_mean_unclipped``
    is the mean over the gauges the lab measured (G5..G9).  Until session 10, G10 was read as a crest of
    0.0533 m, and these runs read 20-50 % over it from 1.5 cm down: that was read as the lab's wave
    breaking between G9 and G10, which the clipped record does not show;
  * two runs at one spacing, one from 1.3 s and one from 4.35 s of still water before the wave (the rows *,
    2026-12-20 session 8, read again by today's readers in session 11: benchmarks/flume_convergence.py), differ
    as much as neighbouring spacings: run-up 0.207 / 0.186, 0.258 / 0.296, 0.304 / 0.370 m at 1.5 / 1 /
    0.75 cm (up to 22 %), peaks 0.081 / 0.102 at 1.5 cm.  The still water is not at rest when the piston moves
    (its lattice packs down and rings: at 7.5 mm 0.66 J and a particle at 0.20 m/s after 1.3 s, 0.32 J and
    0.07 m/s after 4.35 s, against the wave's 5.9 J), and the jet at the wall, from water 3-10 spacings deep,
    is sensitive to it; the longer wait is not always the higher run-up (1.5 cm), so neither history is the
    converged one.  Damping the settling (a = -v / 0.05 s over the first 0.4 s, tried at dx = 0.03 in
    session 11) stops the water for a moment, but it rings again once let go (0.03 J at the end of the
    damping, 1.07 J when the piston moves, 1.28 J undamped; run-up 0.124 / 0.126 m, peaks 0.174 / 0.178):
    the lattice is not the water's rest state, and damping does not find that state, so it was not kept
    (2026-12-24 session 23: the lattice held half a row less water over the slopes, which had to run in from
    offshore as a long wave before the water could rest; in bed-fitted columns the two histories agree within
    0.7 % at 1.5 cm, above);
  * the wall repulsion does not act in these runs: without it (repulsion_range = 0, dx = 0.015, session 11)
    the run-up reads 0.207459 m against 0.207456 m and the peaks 0.0811 against 0.0811;
  * the peak target (10 %, G5..G10) is met from dx = 0.01 down in every stored run (at 1.5 cm by one of the
    two, 0.081 / 0.102), and also on G5..G9 alone; the wave shoals on the slopes as the spacing falls (G9's
    crest 0.057 -> 0.081 m, the lab's 0.080 m);
  * the arrival target (0.2 s) is met from 2 cm to 5 mm in every stored run (G9 sets it; at 3 cm 0.15 / 0.30 s);
    the paddle-driven runs' 0.3-0.5 s lead is set on the 64 d of flat before G4, not on the slopes;
  * the crests reflected from the wall (not in the metrics, which read the incident one) come back early:
    at dx = 5 mm 0.10 / 0.20 / 0.25 s at G9 / G8 / G7, their heights 9 / 12 / 6 % over the lab's (at 1 cm
    0.10 / 0.20 / 0.20 s, 6 / 7 / 0 %): SPH's reflected wave runs 5-9 % faster between the gauges than the
    lab's;
  * the wall run-up grows with resolution, 0.126 -> 0.519 m, fastest below 1.5 cm where the still water at the
    wall (0.047 m) is 3 to 10 spacings deep and a jet forms, and at dx = 5 mm it passes the lab's 0.457 m (14
    % over: a coherent sheet at the wall, 0.14 -> 0.52 -> 0.29 m over 0.5 s, not a droplet).  It has not
    converged (0.258 / 0.370 / 0.519 m over 1 / 0.75 / 0.5 cm): the next spacings, and c_factor 13 (c0 was 7.1
    x the jet's speed), are GPU runs (python -m sph run composite-beach --backend cuda --set wave_maker=record
    --set stop=wall --set dx=0.0035 --set c_factor=13).  The paddle-driven runs at the same spacings (0.156 m
    at 1.5 cm) and the shallow-water model (0.087 m) stay far under it.  A jet's height varies from run to run
    at one spacing: dx = 0.01 reads 0.258 m from 1.3 s of still water and 0.296 m from 4.35 s, dx = 0.0075
    0.304 m and 0.370 m;
  * driven from the lab's own G9 record instead (a 0.9 m flume, 2026-12-21 session 14: --set case=custom
    --set wave_maker=record --set record=<the lab's case-B G9 column as t,eta> --set record_x=22.33 --set
    stop=wall --set c_factor=15 --set gauges=22.8; 4266 / 9274 / 16263 particles, 43592 / 62448 / 87752
    steps, 430 / 1269 / 2472 s at dx = 5 / 3.5 / 2.5 mm): wall run-up 0.284 / 0.362 / 0.358 m, the highest
    fluid at the face 0.342 / 0.421 / 0.515 m, against 0.519 m at 5 mm from G4.  The sheet levels off 22 %
    under the lab's 0.457 m.  (Session 14 doubted the piston, Goring's permanent-form relation at H/h =
    0.69; the dispersive reference's own depth-averaged velocity at the crest stands within 1.5 % of that
    relation at G9, +0.3 / +2.6 / +1.6 % at G6 / G7 / G8, where the shallow-water simple wave's relation reads
    7-13 % over it: tests/test_reference.py::test_sgn_record_for_a_nested_run_of_bp5.)  The
    first two finer runs went over the end wall, then 3 depths (0.35 m) above the still water, hence
    ``wall_height``;
  * nested in the dispersive reference at the lab's G8 (record=sgn, 2026-12-21 session 15: --set
    wave_maker=record --set record=sgn --set record_x=20.86 --set stop=wall --set c_factor=13; the flume
    2.37 m long; 1 thread): wall run-up (the sheet) 0.209 / 0.266 / 0.355 / 0.405 m at dx = 2 / 1 / 0.5 /
    0.35 cm (1418 / 4227 / 13217 / 25133 particles, 12827 / 25752 / 51720 / 74151 steps, 30 / 119 / 872 /
    2581 s), 11.4 % under the lab at 3.5 mm; the highest fluid at the face 0.489 / 0.598 m at 5 / 3.5 mm;
    G9's first crest 16 / 11 / 1.1 / 3.6 % off the lab's, crest times within 0.19 / 0.09 / 0.14 / 0.14 s.
    At 2.5 mm (46357 particles, 69621 steps to 276.4 s, after the run-up; 4878 s on 2 threads): the sheet
    0.375 m, the highest fluid 0.872 m, G9 8.5 % over the lab, 0.14 s.  The lab's own G8 record (Goring's
    relation) at 5 mm: 0.371 m, the top 0.428 m, G9 within 0.8 %.  At 5 mm the nested run costs 872 s
    against the G4-driven run's 7236 s on 2 threads.  So with the wave delivered within a few per cent,
    the sheet levels off at 0.36-0.41 m over 5 / 3.5 / 2.5 mm (11-22 % under the lab's 0.457 m, as the
    G9-driven study found), while the highest fluid, the jet's tip that SPH breaks into drops more than a
    kernel support apart, climbs past it with every refinement (0.49 / 0.60 / 0.87 m);
  * those runs had Adami's wall pressure, whose hydrostatic jump also runs along the wall and held thin
    water up (a lone particle beside a vertical wall fell at 0.69 g: benchmarks/wall_film_fall.py).  With
    the along-wall jump scaled by the weight the fluid carries (sph.terms.wall_pressure, session 16: thin
    water falls at 1.00 g), the same nested runs read the sheet 0.1995 / 0.256 / 0.327 / 0.444 m at dx = 2 /
    1 / 0.5 / 0.35 cm (was 0.209 / 0.266 / 0.355 / 0.405; 22 / 68 / 1137 / 3519 s, 1 / 2 / 1 / 1 threads),
    and 0.387 m at 4 mm (19490 particles, 64660 steps; the highest fluid 0.560 m, G9 within 2.3 %),
    the highest fluid 0.1995 / 0.256 / 0.425 / 0.565 m, G9 within 16 / 9.3 / 0.7 / 5.7 %, crest times
    within 0.18 / 0.18 / 0.13 / 0.13 s.  At 3.5 mm the sheet is 2.9 % under the lab's 0.457 m (the 3.5 mm
    run was interrupted at 277.82 s, after the run-up: the sheet peaked at 276.12 s).  That was one
    spacing's reading: at 2.5 mm (2026-12-21 session 17, 46357 particles, 75020 steps) the sheet peaks at
    276.17 s at 0.377 m, 17.4 % under the lab (Adami's walls there: 0.375 m), G9 and G10 crests within 3.0 %
    on average, arrival within 0.13 s.  So over 5 / 4 / 3.5 / 2.5 mm the sheet reads 0.327 / 0.387 / 0.444 /
    0.377 m: it is not converged, it scatters about 0.38-0.44 m, and the 10 % target is not met.  (Not because
    of the still water's layout: at 4 and 3.5 mm its last column stood 1.0 / 0.64 dx from the wall, at 5 and
    2.5 mm 0.5 dx; with the columns fitted to the wall, cases/_flume.fluid_lattice, the 4 mm run reads the
    sheet 0.3876 m, the highest fluid 0.482 m, 19508 particles, 64501 steps, 622 s on 2 threads; 2026-12-24
    session 21.)  The 2.5 mm
    run diverged at 276.71 s, 0.54 s after that peak: a particle's density fell 21.5 % under rho0 in the
    jet, whose 4.18 m/s left c0 only 5.5 x it.  A finer run needs c_factor of about 24 (1.8 x the steps);
  * the speed of sound does not set it at 1 cm and 7.5 mm: c_factor = 13 against 10 (session 10, 1 thread,
    the same code) reads 0.2565 / 0.2584 m at dx = 0.01 (53974 / 41854 steps, 1224 / 1127 s) and 0.301 /
    0.304 m at 0.0075 (72006 / 55911 steps, 3020 / 2299 s), the peaks 0.067 / 0.068 and 0.053 / 0.062;
    at 5 mm, where c0 was 7.1 x the jet, it is not measured (a GPU run, above);
  * nor at 5 mm, nested at G8, nor particle shifting (2026-12-21 session 18, 1 thread beside another run,
    the sheet read every 0.005 s: ``--set output_every=0.005``; 13217 particles): c_factor 13 reads
    0.343 m (51999 steps, 1125 s), 24 0.356 m (c0 15.8 x the fastest particle instead of 6.9 x; 94236
    steps, 1946 s), 13 with shifting A = 0.05 0.352 m (its hook had been broken since the backend seam;
    the highest fluid 0.429 / 0.388 / 0.452 m).  Within 4 % of each other, about the 3 % by which the same
    run moves when only its output times change (0.337 against 0.327 m on the 0.05 s grid): at 5 mm neither
    the sound speed nor the particles' disorder sets the sheet, the spacing does.  Read every 0.05 s, the
    sheet's peak came 0.006 m (1.8 %) under the 0.005 s reading, hence :meth:`cases._flume.Probe.watch`;
  * the film at the wall (2026-12-22 session 19; nested at G8, c_factor 13, dx = 5 mm, the fluid within 0.15 m
    of the face saved every 0.5 ms from 275.85 to 276.5 s; 13217 particles, 2 threads, 786 s): the jet climbs
    the face at 2.4 m/s at 275.95 s; by 276.0 s the water above 0.29 m is one column of particles (3-4 per
    2 cm within 2 dx of the face, 0.5-1.5 dx of water per height) rising at 1.1-1.2 m/s, and the column
    stretches by opening gaps: the sheet reads 0.347 m at 276.039 s (wall_sheet_top_thickness_over_dx 0.76),
    when its first gap wider than the support opens at 0.30-0.34 m, while the column's upper part climbs on to
    0.429 m (wall_top_max) by 276.16 s, 6 % under the lab's 0.457 m.  A window 1 to 10 dx wide reads the same
    sheet (0.335-0.347 m): the sheet does not lean off the face.  So at 5 mm the run-up above 0.3 m is carried
    by water thinner than one spacing, which SPH represents only as a column with gaps: the sheet's reading
    stops at the first gap, the highest fluid follows the column's top, and the lab's value lies between them.
    The same diagnosis run first on a stale compiled cache (the bug sph/__init__ describes: an
    earlier version's compiled terms) read 0.372 / 0.477 m.  At dx = 3.5 mm (2026-12-23 session 20, the same
    nested run through the CLI: 25133 particles, 73927 steps, 3144 s on 1 thread) the sheet reads 0.4437 m
    (error 0.030; session 16's stored 0.443686 m reproduced), the highest fluid 0.567 m, and the sheet's top
    4 dx is 0.75 dx thick: from 0.25 m up the water on the face is 1-2 dx thick, with empty 2 dx bins at
    0.36-0.45 m that the sheet's reach bridges (wall_film.csv), so the sheet is no better resolved than at
    5 mm and 3.5 mm's 3 % is one spacing's reading;
  * zeroing the gauges on the settled still water (SPH's surface 0.15-0.25 dx below the nominal level) lowers
    the peak error at the coarse spacings and raises it a little at the fine ones (session 9, G10 read as a
    crest: 0.250 -> 0.201 at 3 cm, 0.145 -> 0.122 at 2 cm, 0.125 -> 0.131 at 0.75 cm: G5 reads 11 % over the
    lab's 0.053 m, which is itself 6 % under G4's 0.056 m one metre before it).
"""
from __future__ import annotations

import functools
import math
import sys
from dataclasses import dataclass
from importlib import resources

import numpy as np
import pandas as pd

from reference.solitary import bp5_gauge_positions, bp5_runup, load
from sph.case import CaseResult, config_params
from sph.config import ConfigError, check_memory, param

from . import _flume as fl
from ._common import main

NAME = "composite-beach"
DESCRIPTION = "NTHMP BP5: solitary wave over a composite beach, run-up on a vertical wall (CHL lab, cases A/B)"
EQUATIONS = "(4), (5), (9)"

LAB_GAUGES = ("G5", "G6", "G7", "G8", "G9", "G10")   # the gauges the lab comparison averages over
BACK_GAUGE = "G5"
# stop=wall: the run ends this long after the crest's long-wave arrival at the wall (the crest leaving the paddle
# at its peak speed, or the record's crest, plus int dx / sqrt(g h) to the wall): the lab's run-up comes about
# 0.5 s after G10's crest, 0.43 m before the wall.  Until 2026-12-20 it was 2.5 s after the paddle's first move
# plus the travel time: case A's slow paddle (peak speed 3.5 s after its first move, B's 2.15 s) then ended
# at 279.1 s, before the lab's crest reached G10 (280.2 s), and its run-up was not compared
WALL_WAVES = 12.0   # default end-wall height over the wave's height: BP5 B's jet climbs 8.1 H (0.457 m from
#                     G4's 0.056 m crest); 3 depths alone left the wall 0.35 m high in a run driven from the lab's
#                     G9 (0.116 m deep), under the lab's jet: at dx = 3.5 and 2.5 mm it went over (2026-12-21)
WALL_RUNUP_TIME = 1.5
# SPH's still water laid on the lattice settled in its first 0.5 s and its surface sank 0.15-0.25 dx (2026-12-20
# session 9: -0.17 / -0.16 / -0.18 / -0.19 dx over G6..G10 at dx = 0.03 / 0.02 / 0.01 / 0.0075, case B from G4),
# 2-5 % of BP5's crests: it fell into the dz/2 gap the lattice left over the slopes (cases/_flume.fluid_lattice).
# In bed-fitted columns (the default since 2026-12-24 session 23) it reads +0.01 to +0.04 dx (G5..G10 at dx =
# 0.03 / 0.02 / 0.015: +0.2 to +1.2 mm, +0.2 to +0.5 mm, +0.3 to +0.4 mm).
# Each gauge, and the wall, is zeroed on its mean reading over the last ZERO_WINDOW before the wave maker's
# first move, as a lab's gauges are zeroed on still water; a run whose wave maker moves before STILL_TIME
# starts that much sooner, the maker at rest (a paddle at its first x, a record at still water)
STILL_TIME = 1.0
ZERO_WINDOW = 0.5
# the wall's run-up is watched this many times per output interval (cases/_flume.Probe.watch)
WATCH_PER_OUTPUT = 10
CUT_LEFT = 0.1   # a record that still reads this fraction of its first crest where it is cut gets a warning


def _lab_file(name: str) -> str:
    return str(resources.files("reference").joinpath("data", "nthmp", name))


@dataclass(frozen=True)
class Config(fl.FlumeNumerics):
    wall_slip: str = param("free-slip", choices=("no-slip", "free-slip"),
                           help="walls: free-slip (the lab's smooth concrete bed; no viscous pairs with walls) "
                                "or no-slip")
    case: str = param("B", choices=("A", "B", "custom"),
                      help="lab case A (H/d 0.039) or B (0.264), or custom (your own paddle file)")
    paddle: str = param("", help="paddle trajectory CSV (columns t,x: face position [m] vs time [s] on the "
                                 "file's clock); required for custom, the lab's file for A and B")
    bathymetry: str = param("", help="bed CSV (columns x,z [m], x increasing; last x = the vertical end wall); "
                                     "empty = the lab's composite beach")
    water_level: float = param(0.218, help="still-water level z [m] in the bathymetry's frame (lab: 0.218)")
    gauges: str = param("", help="gauge x positions [m], comma-separated (columns x_<value>); empty = the lab's")
    dx: float = param(0.03, positive=True, help="particle spacing [m]")
    h_factor: float = param(2.0, min=1.2, max=2.0,
                            help="smoothing length over spacing h/dx (2: the flat-bed crest speed of "
                                 "theory; 1.5 runs 4 % fast, see the docstring)")
    t_end: float = param(0.0, nonnegative=True,
                         help="end time on the paddle file's clock [s] (0 = run-up on the wall and the "
                              "reflection back past the first gauge)")
    output_every: float = param(0.05, nonnegative=True, help="gauge interval [s] (the lab's: 0.05)")
    gauge_zero: str = param("still", choices=("still", "nominal"),
                            help="still: gauges and wall zeroed on their settled still water before the wave "
                                 "maker moves, as a lab's are; nominal: above the nominal still-water level")
    # both references: at most 5 cm (a quarter of the lab's depth); at 0.5 m the dispersive one read case B's
    # crests 48 % off instead of 5 % (2026-12-21 session 14), a coarse grid gives a wrong reference silently
    nswe_dx: float = param(0.005, nonnegative=True, max=0.05,
                           help="cell size [m] of the shallow-water reference run from the lab's incident gauge "
                                "(cases A and B on the lab's beach; 0 = off)")
    sgn_dx: float = param(0.01, nonnegative=True, max=0.05,
                          help="grid spacing [m] of the dispersive Serre-Green-Naghdi reference run from the lab's "
                               "incident gauge, up to breaking (cases A and B on the lab's beach; 0 = off)")
    wave_maker: str = param("paddle", choices=("paddle", "record", "solitary"),
                            help="paddle: the paddle file's trajectory; record: a piston at record_x sending a "
                                 "free-surface record (the lab's incident gauge G4 for A and B, as the NTHMP "
                                 "runs BP5); solitary: Goring's (1978) piston at the bed's first x making a "
                                 "solitary wave wave_height high")
    wave_height: float = param(0.0, nonnegative=True,
                               help="wave_maker=solitary: the solitary wave's height H [m] above the still water "
                                    "at the paddle (H/d in (0, 0.8])")
    piston_wave: str = param("rayleigh", choices=("rayleigh", "boussinesq", "grimshaw"),
                             help="wave_maker=solitary: the solitary wave whose depth-averaged speed the piston "
                                  "follows: rayleigh (Guizien & Barthelemy 2002: keeps its height), boussinesq "
                                  "(Goring 1978) or grimshaw (third order, Grimshaw 1971); the last two lose "
                                  "height while the wave forms at large H/d")
    record: str = param("", help="wave_maker=record: free-surface record CSV (columns t,eta: elevation above still "
                                 "water [m] vs time [s]; optional u: depth-averaged velocity [m/s], which the "
                                 "piston then follows); empty = the lab's G4 record of case A or B; sgn = the "
                                 "dispersive reference's eta and u at record_x, run from the lab's G4 (SPH "
                                 "nested in it)")
    record_x: str = param("", help="wave_maker=record: x [m] where the record was taken (the piston's rest face); "
                                   "empty = the lab's G4 of case A or B")
    record_until: float = param(0.0, nonnegative=True,
                                help="wave_maker=record: time on the record's clock after which it reads still "
                                     "water (0 = its highest crest plus the long-wave travel time to the end wall, "
                                     "before the wall's reflection comes back)")
    stop: str = param("reflection", choices=("reflection", "wall"),
                      help="with t_end = 0: stop after the reflection passes back the first gauge, or "
                           "2.5 s after the long-wave arrival at the wall (the run-up)")
    wall_height: float = param(0.0, nonnegative=True,
                               help="end wall's top above the still water [m] (0 = the larger of 3 x the depth "
                                    "at the wave maker and WALL_WAVES x the wave's height)")

    def check(self):
        super().check()
        setup(self)

    @classmethod
    def quick(cls):
        # CI: to just after the run-up on the wall (t = 280.1 s; 279 s until 2026-12-20, see WALL_RUNUP_TIME), at
        # the case's h = 2 dx.  Until 2026-12-24 session 23 it kept h = 1.5 dx: with the still water on the
        # lattice the water over G9 (2.9 dx deep) threw up a 0.05 m bump at 268 s, 7 s before the wave
        # (measured 2026-12-15 session 3: arrival error 7.65 s there), as it fell into the lattice's gap over
        # the slope.  In bed-fitted columns it does not (measured 2026-12-24, 1 thread beside another run:
        # h = 2 dx 5142 particles, 20986 steps, 57 s, peaks 0.276 low, arrival 0.45 s, run-up 0.093 m; h = 1.5 dx
        # 4500, 27817, 45 s, 0.516, 0.60 s, 0.064 m: the lattice's 0.302 at h = 1.5 dx was read from a zero it
        # had sunk to, 18 mm under the still water at G9 and G10)
        return cls(dx=0.04, stop="wall")

    def lab_wave(self) -> bool:
        """The lab's own wave (its paddle file, its G4 record, or the dispersive reference carrying that
        record), which the lab's records measure."""
        own = {"record": self.record not in ("", "sgn"), "paddle": self.paddle}.get(self.wave_maker, True)
        return self.case in ("A", "B") and not own

    def record_source(self, depth_at) -> tuple:
        """(t, eta, x_rest, label, u or None) of the record a wave_maker=record piston sends; ``depth_at(x)``
        is the still water's depth there."""
        if self.record_x:
            try:
                x_rest = float(self.record_x)
            except ValueError:
                raise ConfigError(f"parameter 'record_x' must be a number (x [m]), got {self.record_x!r}") from None
            if not math.isfinite(x_rest):
                raise ConfigError(f"parameter 'record_x' must be finite, got {self.record_x!r}")
        elif self.case in ("A", "B"):
            x_rest = bp5_gauge_positions()[f"G4{self.case}"]
        else:
            raise ConfigError("parameter 'record_x' is required for case=custom with wave_maker=record (x [m] "
                              "where the record was taken)")
        if self.record == "sgn":
            if self.case not in ("A", "B") or self.bathymetry:
                raise ConfigError("parameter 'record': sgn (the dispersive reference run from the lab's G4) needs "
                                  "case A or B on the lab's beach")
            if not self.record_x:
                raise ConfigError("parameter 'record_x' is required with record=sgn (x [m] where SPH takes over "
                                  "from the dispersive reference)")
            depth_at(x_rest)
            x4 = bp5_gauge_positions()[f"G4{self.case}"]
            if not x4 < x_rest:
                raise ConfigError(f"parameter 'record_x' ({x_rest:g} m) must lie past the lab's G4 ({x4:g} m), "
                                  "where the dispersive reference starts")
            t, eta, u = sgn_record(self, x_rest)
            return t, eta, x_rest, f"the dispersive reference at x = {x_rest:g} m (from the lab's G4)", u
        if self.record:
            t, eta, _, u = fl.read_record(self.record, depth_at(x_rest), g=self.g)
            return t, eta, x_rest, self.record, u
        if self.case == "custom":
            raise ConfigError("parameter 'record' is required for case=custom with wave_maker=record "
                              "(CSV with columns t,eta)")
        lab = load(f"bp5_gauges_{self.case}.csv")
        return (lab.t.to_numpy(dtype=float), lab.G4.to_numpy(dtype=float), x_rest, f"the lab's G4 ({self.case})",
                None)

    def paddle_file(self) -> str:
        if self.case == "custom":
            if not self.paddle:
                raise ConfigError("parameter 'paddle' is required for case=custom (CSV with columns t,x)")
            return self.paddle
        return self.paddle or _lab_file(f"bp5_paddle_{self.case}.csv")


SGN_RECORD_DT = 0.01   # [s] between the rows of a record=sgn record (the lab's: 0.05)


def lab_incident_record(case: str, level: float, g: float) -> tuple:
    """(bed polyline, x of G4, t, eta) of the lab's case A or B: its incident gauge G4's record, cut to still
    water once its wave has passed (:func:`record_cut`), which the grid references start from."""
    lab = load(f"bp5_gauges_{case}.csv")
    bed = load("bp5_geometry.csv")[["x", "z"]].to_numpy(dtype=float)
    x_in = bp5_gauge_positions()[f"G4{case}"]
    t = lab.t.to_numpy(dtype=float)
    eta = lab.G4.to_numpy(dtype=float).copy()
    eta[t > record_cut(t, eta, bed, level, x_in, g)] = 0.0
    return bed, x_in, t, eta


def sgn_record(cfg: Config, x_rest: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(t, eta, u) at ``x_rest`` in the dispersive reference (reference.sgn.composite_beach_from_record, at
    cfg.sgn_dx, 0.01 m if 0) run from the lab's G4 record of case A or B, cut as :func:`_reference_comparison`
    cuts it, every SGN_RECORD_DT on the lab's clock: the wave that SPH, nested, takes over at x_rest.

    The reference runs on past its breaking point (``past_break``): at x_rest, offshore of it, the water
    has not heard of the break until the disturbance comes back, after the wave has passed (case B:
    McCowan's limit at 275.5 s near G9; the crest passes G8 at 274.35 s, and by 275.5 s G8 reads 0.005 m and
    0.04 m/s).  The record reads still water from where the unbroken solver fails; the piston cuts it, as
    any record, at its first crest plus the long-wave travel time to the wall (:func:`record_cut`: the
    unbroken model's reflected crest, which follows, stands higher at G7..G9 than its incident one)."""
    t, e, u = _sgn_record(cfg.case, cfg.water_level, cfg.g, cfg.sgn_dx or 0.01, x_rest)
    return t.copy(), e.copy(), u.copy()


@functools.lru_cache(maxsize=4)
def _sgn_record(case: str, level: float, g: float, dx: float, x_rest: float):
    """sgn_record's run, once per input (a run's setup is checked before it runs, and read again)."""
    from reference.sgn import composite_beach_from_record

    bed, x_in, t, eta = lab_incident_record(case, level, g)
    t_out = np.arange(t[0], t[-1] + 1e-9, SGN_RECORD_DT)
    r = composite_beach_from_record(bed, level, x_in, t, eta, t_out, {"x": x_rest}, dx=dx, g=g, cfl=0.5,
                                    past_break=True)
    e, u = r["x"], r["u"]["x"]
    bad = ~(np.isfinite(e) & np.isfinite(u))
    e[bad], u[bad] = 0.0, 0.0
    return t_out, e, u


def piston_height(u: float, depth: float, g: float) -> float:
    """Height [m] of the wave a piston pushing at speed ``u`` makes in water ``depth`` deep: the shallow-
    water simple wave, u = 2 (sqrt(g (d + H)) - sqrt(g d)), so H = d [(1 + u / (2 sqrt(g d)))^2 - 1]
    (linear theory's H = u d / sqrt(g d) to first order).  For a Goring paddle, whose peak speed is
    c H / (d + H), the lab's case-B paddle file gives 0.267 d (0.264 d measured, 0.30 programmed; the linear form 0.250 d), case A's 0.052 d (0.039 measured, 0.05 programmed)."""
    return depth * ((1.0 + u / (2.0 * math.sqrt(g * depth))) ** 2 - 1.0)


def travel_time(bed: np.ndarray, level: float, x0: float, x1: float, g: float) -> float:
    """Long-wave travel time int dx / sqrt(g h(x)) from x0 to x1, or to the still-water shoreline where a
    user's bed reaches the level before x1 (h clipped at 1 mm; integrable, 1/sqrt(h), at the shoreline).

    Until 2026-12-18 the dry land behind such a shoreline counted at h = 1 mm (10 s per metre): a custom
    beach 0.5 m short of its end wall ran 35 s instead of 14."""
    x1 = min(x1, fl.wet_end(bed, level, x0))
    if x1 <= x0:
        return 0.0
    xs = np.linspace(x0, x1, 2001)
    h = np.maximum(level - np.interp(xs, bed[:, 0], bed[:, 1]), 1e-3)
    return float(np.trapezoid(1.0 / np.sqrt(g * h), xs))


@dataclass
class Setup:
    spec: fl.FlumeSpec
    t_end: float           # the run's clock (0 = the paddle file's first row)
    lab: bool              # lab geometry and gauges
    H_over_d: float
    depth: float           # still water at the paddle [m]
    t_move: float = 0.0    # the wave maker's first move (the record's 5 % front) on the run's clock
    warnings: tuple = ()   # lines for stderr before the run (a clipped record)


def setup(cfg: Config) -> Setup:
    """Read and check every input (bathymetry, paddle, gauges), before any computing."""
    if cfg.bathymetry:
        bed = fl.read_bathymetry(cfg.bathymetry)
        level = cfg.water_level
    else:
        bed = load("bp5_geometry.csv")[["x", "z"]].to_numpy(dtype=float)
        level = cfg.water_level
    x_wall = float(bed[-1, 0])
    # a file or value the chosen wave maker does not read is refused, not ignored (a record given without
    # wave_maker=record would otherwise run the lab's paddle)
    reads = {"paddle": {"paddle": cfg.paddle},
             "record": {"record": cfg.record, "record_x": cfg.record_x, "record_until": cfg.record_until},
             "solitary": {"wave_height": cfg.wave_height,
                          "piston_wave": cfg.piston_wave if cfg.piston_wave != "rayleigh" else ""}}
    for other, keys in reads.items():
        for key, value in keys.items():
            if value and other != cfg.wave_maker:
                raise ConfigError(f"parameter '{key}' is read only with wave_maker={other} (this run: "
                                  f"wave_maker={cfg.wave_maker}); set wave_maker={other} or leave {key} out")
    warnings = []
    if cfg.wave_maker == "solitary":
        # Goring's piston at the bed's first x (the lab's paddle rest face on its own bed), at rest for
        # STILL_TIME, its clock 0 where it starts
        x_paddle = float(bed[0, 0])
        fl.check_water(bed, level, x_paddle)
        d0 = level - float(np.interp(x_paddle, bed[:, 0], bed[:, 1]))
        if not 0.0 < cfg.wave_height <= 0.8 * d0:
            raise ConfigError(f"parameter 'wave_height' ({cfg.wave_height:g} m) must give H/d in (0, 0.8] in the "
                              f"{d0:.4g} m of still water at the paddle (x = {x_paddle:.10g} m): at most "
                              f"{0.8 * d0:.4g} m")
        wave = fl.GoringPaddle(cfg.wave_height, d0, cfg.g, start=STILL_TIME, wave=cfg.piston_wave)
        tt = np.linspace(0.0, wave.t_stop, 801)
        t = tt - STILL_TIME
        x = x_paddle + np.array([wave.position(s) for s in tt])
        t_front = 0.0
    elif cfg.wave_maker == "record":
        def depth_at(xr):
            if not bed[0, 0] <= xr < x_wall:
                raise ConfigError(f"parameter 'record_x' ({xr:g} m) lies outside the bed ({bed[0, 0]:g} .. "
                                  f"{x_wall:g} m)")
            fl.check_water(bed, level, xr)
            return level - float(np.interp(xr, bed[:, 0], bed[:, 1]))
        tr, eta, x_paddle, source, u_rec = cfg.record_source(depth_at)
        d_rec = depth_at(x_paddle)
        clip = fl.clipped_crest(tr, eta, fl.first_peak(tr, eta)[1])
        if clip:
            warnings.append(f"{source}: its crest is held flat at {clip[0]:.4g} m from t = {clip[1]:g} "
                            f"to {clip[2]:g} s, as a gauge at the top of its range reads (cases/_flume."
                            "clipped_crest): the piston sends the clipped wave, lower than the wave that "
                            "passed")
        if cfg.record_until > 0:
            if not tr[0] < cfg.record_until:
                raise ConfigError(f"parameter 'record_until' ({cfg.record_until:g} s) must come after the record's "
                                  f"first row (t = {tr[0]:g} s)")
            t_cut = cfg.record_until
        else:
            t_cut = record_cut(tr, eta, bed, level, x_paddle, cfg.g)
            left = float(np.interp(t_cut, tr, eta))
            crest = fl.first_peak(tr, eta)[0]
            if abs(left) > CUT_LEFT * crest:
                warnings.append(f"{source}: it still reads {left:.3g} m ({abs(left) / crest:.0%} of its first "
                                f"crest) where it is cut to still water, t = {t_cut:.4g} s (its first crest "
                                f"plus the travel time to the end wall, when the wall's reflection comes "
                                f"back): x = {x_paddle:g} m lies too near the wall for this wave, and the "
                                f"piston sends it short; take the record farther out (or set record_until)")
        k = fl.record_start(tr, eta)   # the still water before the wave is not computed
        tr, eta = tr[k:], eta[k:]
        u_rec = None if u_rec is None else u_rec[k:]
        # STILL_TIME of still water before the wave's 5 % front (the piston's first move; a measured
        # record's still water may jitter it from its first row)
        t_front = float(tr[np.flatnonzero(np.abs(eta) >= 0.05 * np.max(np.abs(eta)))[0]])
        lag = STILL_TIME - (t_front - tr[0])
        if lag > 0:
            tr, eta = np.concatenate([[tr[0] - lag], tr]), np.concatenate([[0.0], eta])
            u_rec = None if u_rec is None else np.concatenate([[0.0], u_rec])
        wave = fl.RecordPiston(tr, eta, x_paddle, d_rec, cfg.g, t_cut, u=u_rec)
        t, x = wave.t_rows + wave.t0, wave.x_rows + wave.x0
    else:
        t, x, where = fl.read_paddle(cfg.paddle_file())
        x_paddle = float(x[0])
        moving = np.flatnonzero(np.abs(x - x[0]) > 1e-9)
        t_front = float(t[moving[0]]) if moving.size else float(t[0]) + STILL_TIME   # its first move
        lag = STILL_TIME - (t_front - t[0])
        if lag > 0:   # at rest at its first x before the first row
            t, x, where = np.concatenate([[t[0] - lag], t]), np.concatenate([[x[0]], x]), [where[0]] + list(where)
        fl.check_water(bed, level, x_paddle)
        if x_paddle >= x_wall:
            raise ConfigError(f"parameter 'paddle': its first x ({x_paddle:g} m) lies beyond the end wall "
                              f"({x_wall:g} m)")
        wave = fl.TrajectoryPaddle(t, x)
    lab_geom = not cfg.bathymetry
    if cfg.gauges:
        try:
            xs = [float(v) for v in cfg.gauges.split(",") if v.strip()]
        except ValueError:
            raise ConfigError(f"parameter 'gauges' must be comma-separated numbers, got {cfg.gauges!r}") from None
        # named by the shortest decimal that reads back as the value: a survey frame's 512345.75 m is not
        # rounded to 6 digits (until 2026-12-24 ``:g``: x_512346, and 512347.2 and 512347.4 one column)
        gauges = {f"x_{np.format_float_positional(v, trim='-')}": v for v in xs}
        if len(gauges) < len(xs):
            raise ConfigError(f"parameter 'gauges': a position is given twice in {cfg.gauges!r}")
    elif lab_geom:
        # a record's piston stands at the lab's incident gauge, which it reproduces: the incident gauges go
        gauges = {k: v for k, v in bp5_gauge_positions().items()
                  if cfg.wave_maker == "paddle" or (not k.startswith("G4") and v > x_paddle)}
    else:
        raise ConfigError("parameter 'gauges' is required with your own bathymetry (comma-separated x [m])")
    for name, xg in gauges.items():
        if not x_paddle < xg < bed[-1, 0]:
            raise ConfigError(f"parameter 'gauges': {name} at x = {xg:.10g} m lies outside the flume "
                              f"({x_paddle:.10g} .. {bed[-1, 0]:.10g} m)")
    first = min(gauges.values())
    k = int(np.argmax(x))
    if x[k] >= first - 2.0 * cfg.dx:
        if cfg.wave_maker == "solitary":
            raise ConfigError(f"parameter 'wave_height': the piston ({cfg.piston_wave}) for H = {cfg.wave_height:g} m strokes "
                              f"{x[k] - x_paddle:.4g} m, to x = {x[k]:.10g} m, at or past the first gauge "
                              f"({first:.10g} m, less 2 dx): put the gauges farther from the bed's first x")
        if cfg.wave_maker == "record":
            raise ConfigError(f"parameter 'record': the piston sending {source} reaches x = {x[k]:.4g} m at "
                              f"t = {t[k]:.4g} s, at or past the first gauge ({first:g} m, less 2 dx)")
        raise ConfigError(f"parameter 'paddle': {cfg.paddle_file()} line {where[k]}: the stroke reaches "
                          f"x = {x[k]:g} m, at or past the first gauge ({first:g} m, less 2 dx)")
    depth = level - float(np.interp(x_paddle, bed[:, 0], bed[:, 1]))
    if depth < 4 * cfg.dx * (1 - 1e-9):
        raise ConfigError(f"parameter 'dx' ({cfg.dx:g} m) must be at most depth/4 ({depth / 4:g} m)")
    # the wave maker's first move on the run's clock: a record's 5 % front stands for it (a measured record's
    # still water may jitter the piston from its first row); a paddle that never moves, STILL_TIME
    t_move = t_front - float(t[0])
    if cfg.wave_maker == "solitary":
        H_over_d = cfg.wave_height / depth
        t_crest = STILL_TIME + wave.p.t0   # the crest passes the moving paddle
    elif cfg.wave_maker == "record":
        H_over_d = wave.H / depth
        # the crest leaves at the record's first (the incident wave's: record_cut)
        t_crest = fl.first_peak(tr, eta)[1] - float(t[0])
    else:
        tt = np.linspace(0.0, wave.t_stop, 8 * len(t))
        u = np.abs([wave.velocity(s) for s in tt])
        if cfg.case in ("A", "B") and not cfg.paddle:
            H_over_d = float(bp5_runup(cfg.case)["actual_H_over_d"])
        else:
            H_over_d = piston_height(max(float(u.max()), 1e-6), depth, cfg.g) / depth
        t_crest = float(tt[np.argmax(u)])   # the crest leaves the paddle at its peak speed
    back = gauges.get(BACK_GAUGE, first)
    t_wall = travel_time(bed, level, x_paddle, x_wall, cfg.g)
    if cfg.t_end > 0:
        if cfg.t_end <= t[0]:
            what = {"record": "run's start, RECORD_LEAD before the record's wave",
                    "solitary": "run's start, STILL_TIME before Goring's piston starts at t = 0"}.get(
                cfg.wave_maker, "run's start, the paddle file's first row or STILL_TIME before its first move")
            raise ConfigError(f"parameter 't_end' ({cfg.t_end:g} s) must come after the {what} "
                              f"(t = {t[0]:g} s)")
        t_end = cfg.t_end - t[0]
    elif cfg.stop == "wall":
        t_end = t_crest + t_wall + WALL_RUNUP_TIME
    else:
        t_end = t_move + 1.1 * (t_wall + travel_time(bed, level, back, x_wall, cfg.g))
    # a user's bed may reach the still-water level before the wall: then the run-up is the wet contact
    # line on that beach, tracked from where the water is 3 dx deep (always wet) up to the wall
    shore = fl.wet_end(bed, level, x_paddle)
    beach = None
    if shore < x_wall - cfg.dx:
        xs = np.linspace(x_paddle, shore, 2001)
        deep = xs[level - np.interp(xs, bed[:, 0], bed[:, 1]) >= 3.0 * cfg.dx]
        beach = (float(deep[-1]) if deep.size else x_paddle + cfg.dx, x_wall)
    # a user's sea wall (a crest above the still water with lower or level ground behind it): its overtopping is counted
    crest = fl.sea_wall(bed, level) if cfg.bathymetry else None
    if crest is not None and beach is not None:
        beach = (beach[0], crest[0])   # the run-up on the wall's seaward face, up to its crest
    spec = fl.FlumeSpec(bed=bed, level=level, x_paddle=x_paddle, wave=wave, gauges=gauges, wall_x=x_wall,
                        beach=beach, crest=crest, speed=math.sqrt(cfg.g * depth) * (1.0 + H_over_d),
                        t_clock=float(t[0]),
                        wall_height=cfg.wall_height or max(3.0 * depth, WALL_WAVES * H_over_d * depth))
    L = x_wall - x_paddle
    check_memory(L * depth * 2.0 / cfg.dx**2, 2)
    return Setup(spec, t_end, lab_geom and not cfg.gauges, H_over_d, depth, t_move, tuple(warnings))


def zero_gauges(h: pd.DataFrame, names: list, t_move: float, subtract: bool = True) -> dict:
    """Zero each column ``names`` of the history ``h`` (in place) on its mean over the last ZERO_WINDOW
    before the wave maker's first move ``t_move`` (the run's clock), as a lab zeroes its gauges on still
    water; return the still-water readings (NaN for a column dry there).  ``subtract=False``: read them
    only (gauge_zero=nominal)."""
    rest = dict(zip(names, (float(v) for v in fl.still_means(h, names, t_move - ZERO_WINDOW, t_move))))
    for name in names:
        if subtract and math.isfinite(rest[name]):
            h[name] = h[name] - rest[name]
    return rest


def overtopping(h: pd.DataFrame) -> pd.DataFrame:
    """t (the file's clock), the volume that has passed the sea wall's crest [m^2 per metre of crest], the
    volume behind its top now, and the discharge over the crest [m^2/s] (cases/_flume.overtopping_discharge)."""
    return pd.DataFrame({"t": h.t_clock, "overtopped_volume": h.overtopped_volume, "landed_volume": h.landed_volume,
                         "discharge": fl.overtopping_discharge(h.t_clock, h.overtopped_volume)})


def record_cut(t: np.ndarray, eta: np.ndarray, bed: np.ndarray, level: float, x_in: float, g: float) -> float:
    """The time after which a record taken at ``x_in`` is cut to still water: its first crest (the incident
    wave's, cases/_flume.first_peak) plus the long-wave travel time from x_in to the end wall (later it holds
    the wall's reflection, which a wave maker there would send in again).  Shared by the SPH piston
    (wave_maker=record) and the references' inflow (:func:`nswe_comparison`, :func:`sgn_comparison`).

    Until 2026-12-21 session 15 it took the record's highest crest, which near a wall can be the reflected
    one: the lab's case-A G8 reads 0.0091 m at 277.6 s and, reflected, 0.0098 m at 282.1 s, so a piston
    there sent both, and SPH's G9 read 0.023 m against the lab's 0.011 m.  At the lab's G4 the two agree."""
    return fl.first_peak(t, eta)[1] + travel_time(bed, level, x_in, float(bed[-1, 0]), g)


def shallow_gauges(spec: fl.FlumeSpec, dx: float) -> list[str]:
    """One line for each gauge whose still water is under 2.5 dx deep: there the colour-function level set
    reads low at rest, the kernel support reaching the bed (measured 2026-12-18 at t = 0, python
    /tmp-style check of cases/_flume.surface_elevations on the built scene: a 1:7.5 slope at dx = 0.03
    reads -0.41 / -0.11 / -0.04 dx at 1.7 / 2.1 / 3.0 dx deep, and within 0.001 dx at dx = 0.015 down to
    3.3 dx; BP5's G10, 0.080 m deep, -0.22 dx at dx = 0.04 (2.0 dx), -0.05 dx at 0.03 (2.7 dx)), or it
    stands on dry land (NaN until the water comes)."""
    out = []
    for name, xg in spec.gauges.items():
        depth = spec.level - float(np.interp(xg, spec.bed[:, 0], spec.bed[:, 1]))
        if depth <= 0:
            out.append(f"gauge {name} (x = {xg:.10g} m) stands on dry land at rest ({-depth:g} m above the still "
                       f"water): it reads NaN until water reaches it")
        elif depth < 2.5 * dx:
            out.append(f"gauge {name} (x = {xg:.10g} m) stands in {depth:.3g} m of still water, {depth / dx:.1f} dx: "
                       f"its level set reads low there (gauge_rest_{name} gives the offset at rest); "
                       f"dx <= {depth / 3:.3g} m (3 spacings deep) resolves it")
    return out


def scene_preview(cfg: Config) -> dict:
    """The t = 0 geometry (bed, walls, water polygon, gauge x) without running (for the GUI)."""
    return fl.scene_preview(setup(cfg).spec, cfg.dx, cfg.h)


# SPH's incident crest at a gauge is searched from ARRIVAL_WINDOW s before the lab's: the start's still-water
# sloshing over a shallow gauge at a coarse spacing is not the wave (CI's quick BP5, dx = 0.04, G9 2.9 dx deep:
# 0.04 m for 0.15 s at 262.3 s, 13 s before the wave, once the still water was laid out to the wall,
# 2026-12-24 session 21, read as G9's crest: arrival error 7.25 s); 3 s is 3.4 x the worst arrival error of any
# stored run (0.87 s, benchmarks/results/flume_convergence.csv) and 15 x the 0.2 s target
ARRIVAL_WINDOW = 3.0


def lab_comparison(case: str, g: pd.DataFrame, wall_max: float | None = None) -> tuple[dict, pd.DataFrame]:
    """Metrics against the lab records of case A or B, and the lab records on the lab clock; the run-up
    against ``wall_max`` when given (the run's maximum, read between the outputs too), else g.wall's.

    A gauge is compared only when the run covers the lab's incident crest there (its time in the whole
    record), SPH's crest searched from ARRIVAL_WINDOW before the lab's; otherwise its errors are NaN, and so is
    the run-up error when the run ends before the lab's
    crest at G10, the last gauge before the wall (a run stopped early, or one that ends while the lab
    still has still water: 2026-12-20, case B to 265.2 s divided by G10's zero crest)."""
    lab = load(f"bp5_gauges_{case}.csv")
    t0, t1 = max(lab.t.iloc[0], g.t_clock.iloc[0]), min(lab.t.iloc[-1], g.t_clock.iloc[-1])
    ls, ss = lab[(lab.t >= t0) & (lab.t <= t1)], g[(g.t_clock >= t0) & (g.t_clock <= t1)]
    rel, arr, clipped = [], [], []
    out = {}
    for name in LAB_GAUGES:
        # the incident crest of each record (fl.first_peak), not its maximum, which near the wall may be
        # the reflected crest in one record and the incident one in the other
        t_crest = fl.first_peak(lab.t, lab[name])[1]
        if name in g.columns and t0 <= t_crest <= t1:   # a nested run has no gauges behind its piston
            p_lab, t_lab = fl.first_peak(ls.t, ls[name])
            near = ss[ss.t_clock >= t_lab - ARRIVAL_WINDOW]
            p_sph, t_sph = fl.first_peak(near.t_clock, near[name])
            clip = fl.clipped_crest(ls.t, ls[name], t_lab)
            if clip is None:
                rel.append(abs(p_sph - p_lab) / p_lab)
                # both on 0.05 s samples: rounded to 1 us, so that 275.9 - 275.7 reads 0.2 on either side
                arr.append(round(t_sph - t_lab, 6))
            else:
                # the lab's gauge was at the top of its range: its crest rose at least to the plateau's
                # level, at a time within the plateau; the error is SPH's shortfall below that level and
                # its time's distance from the plateau
                level, ta, tb = clip
                rel.append(max(0.0, level - p_sph) / level)
                arr.append(round(min(0.0, t_sph - ta) + max(0.0, t_sph - tb), 6))
                out[f"gauge_lab_clipped_{name}"] = level
                out[f"gauge_peak_over_clip_{name}"] = p_sph / level - 1.0
                clipped.append(name)
        else:
            rel.append(math.nan)
            arr.append(math.nan)
        out[f"gauge_peak_rel_error_{name}"] = rel[-1]
        out[f"gauge_arrival_error_{name}"] = abs(arr[-1])
    seen = [k for k, e in enumerate(rel) if math.isfinite(e)]
    out["gauge_peak_rel_error_mean"] = float(np.mean([rel[k] for k in seen])) if seen else math.nan
    measured = [rel[k] for k in seen if LAB_GAUGES[k] not in clipped]
    # the strict reading: only the gauges whose crest the lab measured
    out["gauge_peak_rel_error_mean_unclipped"] = float(np.mean(measured)) if measured else math.nan
    out["gauge_arrival_error_max"] = float(np.max([abs(arr[k]) for k in seen])) if seen else math.nan
    # SPH minus lab [s]; negative: SPH early
    out["gauge_arrival_shift_mean"] = float(np.mean([arr[k] for k in seen])) if seen else math.nan
    r_lab = float(bp5_runup(case)["R"])
    out["wall_runup_lab"] = r_lab
    reached = t1 >= fl.first_peak(lab.t, lab[LAB_GAUGES[-1]])[1]
    r = float(np.nanmax(g.wall)) if wall_max is None else wall_max
    out["runup_rel_error"] = abs(r - r_lab) / r_lab if reached else math.nan
    return out, lab


def nswe_comparison(cfg: Config, t_stop: float) -> tuple[dict, pd.DataFrame | None]:
    """The lab case run by the shallow-water reference (reference.nswe.composite_beach_from_record) from the
    lab's incident gauge G4 (its record drives the flume there, as the NTHMP runs BP5) to the wall, at cell
    size ``cfg.nswe_dx`` and with the SPH run's bed friction ``cfg.bed_friction`` (0 by default), to
    ``t_stop`` on the lab clock; its gauges against the lab's with the metrics of
    :func:`lab_comparison` (prefixed ``nswe_``), and its records (t, G5..G10, wall).  The record is cut to
    still water once the incident wave has passed G4 (its crest plus the long-wave travel time to the wall):
    later it holds the wall's reflection, which the inflow would send in again.  A run that ends before the
    lab's records begin (the quick stroke test ends at 261.5 s, the records start at 265.05 s) gets NaN
    metrics and no records (None).

    Measured 2026-12-19 (case B; G4 record from 265.05 s): wall run-up 0.084 / 0.087 / 0.089 m at cells of
    10 / 5 / 2.5 mm (lab 0.457 m), G7..G9 crests 0.047-0.050 m against the lab's 0.070-0.080 m, 0.4 s early:
    a model without dispersion steepens the wave into a bore on the flat and loses the lab's shoaling and the
    jet at the wall, as SPH at the CPU spacings does (0.115 m at dx = 0.03, 0.141 m at 0.02).  Case A: 0.021 m
    (lab 0.027 m)."""
    from reference.nswe import composite_beach_from_record

    def model(bed, x_in, t, eta, t_out, gauges):
        return composite_beach_from_record(bed, cfg.water_level, x_in, t, eta, t_out, gauges, dx=cfg.nswe_dx,
                                           g=cfg.g, friction=cfg.bed_friction)

    m, df = _reference_comparison(cfg, t_stop, model)
    return {f"nswe_{k}": v for k, v in m.items() if k != "t_break"}, df


def sgn_comparison(cfg: Config, t_stop: float) -> tuple[dict, pd.DataFrame | None]:
    """The lab case in the dispersive Serre-Green-Naghdi reference (reference.sgn.composite_beach_from_record:
    no breaking, no bed friction, no wet/dry front), driven from the lab's G4 as :func:`nswe_comparison`
    drives the shallow-water one, at grid spacing ``cfg.sgn_dx``: metrics ``sgn_*`` (those of
    :func:`lab_comparison`) and ``sgn_t_break`` (s, the lab clock: when its crest first stands over McCowan's
    limit of the local still depth; its readings stop there, NaN if it does not), and its records.

    Why: what the shallow-water model lacks on BP5's slopes is dispersion, and this model has it (measured
    2026-12-21 session 14, sgn_dx = 0.01 / 0.005 m, the same to 0.0005 m; crests G5..G10, lab in
    brackets).  Case B: 0.0588 (0.0530), 0.0597 (0.0582), 0.0657 (0.0704), 0.0728 (0.0765), 0.0805 (0.0799)
    m at G5..G9, the lab's shoaling that the shallow-water model (G7..G9 0.047-0.050 m) and SPH at the CPU
    spacings miss (mean error 0.052 over G5..G9, crest times within 0.1 s), then McCowan's limit at t = 275.5 s
    near G9 (the lab's crest there at 275.5 s, at G10 at 275.9 s): G10 and the jet at the wall are beyond it.  Case A (H/d = 0.039, no breaking): G5..G10 0.0093 / 0.0098 / 0.0106 / 0.0108 / 0.0109
    / 0.0147 m (lab 0.0088 / 0.0088 / 0.0091 / 0.0098 / 0.0110 / 0.0171), wall run-up 0.0232 m (lab 0.0274,
    the shallow-water model 0.021; mean crest error 0.080, the shallow-water model's 0.111): the reference for
    SPH's case A: nested in it at G8 (record=sgn, record_x=20.86; 2026-12-21 session 17) SPH reads 0.0222 /
    0.0224 m at dx = 5 / 4 mm (-18.8 / -18.2 %; 12417 / 18490 particles), converged on this feed's shortfall.
    About 20 s (case A) and 7 s (B) at sgn_dx = 0.01 m."""
    from reference.sgn import composite_beach_from_record

    def model(bed, x_in, t, eta, t_out, gauges):
        return composite_beach_from_record(bed, cfg.water_level, x_in, t, eta, t_out, gauges, dx=cfg.sgn_dx,
                                           g=cfg.g, cfl=0.5)

    m, df = _reference_comparison(cfg, t_stop, model)
    return {f"sgn_{k}": v for k, v in m.items()}, df


def _reference_comparison(cfg: Config, t_stop: float, model) -> tuple[dict, pd.DataFrame | None]:
    """A grid reference ``model(bed, x_in, t, eta, t_out, gauges)`` (the solvers' composite_beach_from_record)
    run from the lab's G4 record, cut to still water once its wave has passed (:func:`record_cut`), and read
    against the lab as SPH is (:func:`lab_comparison`); NaN metrics and no records when the run ends before
    the lab's records begin."""
    bed, x_in, t, eta = lab_incident_record(cfg.case, cfg.water_level, cfg.g)
    pos = bp5_gauge_positions()
    gauges = {k: pos[k] for k in LAB_GAUGES}
    keep = (t > t[0]) & (t <= t_stop + 1e-9)
    keys = ("wall_runup_max", "runup_rel_error", "gauge_peak_rel_error_mean", "gauge_arrival_error_max",
            "gauge_arrival_shift_mean")
    if keep.sum() < 2:  # the run ends before the lab's records begin: nothing to compare
        return {**{k: math.nan for k in keys}, "t_break": math.nan}, None
    r = model(bed, x_in, t, eta, t[keep], gauges)
    df = pd.DataFrame({"t_clock": r["t"], **{k: r[k] for k in gauges}, "wall": r["wall"]})
    t_break = float(r.get("t_break", math.nan))
    # a model that breaks is read to its breaking time only: the gauges whose lab crest comes later, and the
    # wall, are not compared (NaN), as for an SPH run that ends there
    m, _ = lab_comparison(cfg.case, df[df.t_clock < t_break] if math.isfinite(t_break) else df)
    if math.isfinite(m["runup_rel_error"]):  # NaN: the run ends before the lab's wave reaches the wall
        m["runup_rel_error"] = abs(r["wall_max"] - m["wall_runup_lab"]) / m["wall_runup_lab"]
    m["wall_runup_max"] = r["wall_max"]
    out = {k: float(m[k]) for k in keys}
    out["t_break"] = t_break
    if math.isfinite(t_break):   # broken before the wall: its wall reading is not the water's
        out["wall_runup_max"] = out["runup_rel_error"] = math.nan
    return out, df.rename(columns={"t_clock": "t"})


def run(cfg: Config, out_dir=None, vtk: bool = False, progress: bool = True) -> CaseResult:
    st = setup(cfg)
    spec = st.spec
    lines = [fl.unresolved_wave(st.H_over_d * st.depth, cfg.dx), *shallow_gauges(spec, cfg.dx), *st.warnings]
    for line in filter(None, lines):
        print(f"{NAME}: warning: {line}", file=sys.stderr)
    every = cfg.output_every or 0.05
    res = fl.run_flume(spec, cfg, st.t_end, every, out_dir, vtk, progress, desc=NAME, runup_key="wall",
                       watch_every=every / WATCH_PER_OUTPUT)
    if res.outcome.status != "ok" and "left the domain" in (res.outcome.reason or ""):
        print(f"{NAME}: a particle left the flume: if it went over the end wall (its top {spec.wall_height:.3g} m "
              f"above the still water), --set wall_height=... raises it", file=sys.stderr)
    h = res.history
    names = list(spec.gauges)
    rest = zero_gauges(h, names + ["wall", "wall_top"], st.t_move, subtract=cfg.gauge_zero == "still")
    gauges = pd.concat([h[["t_clock"]].rename(columns={"t_clock": "t"}), h[names], h[["wall"]]], axis=1)
    # the maxima at the outputs, and between them (Probe.watch, zeroed as the history's column is)
    wall, top = h.wall.to_numpy(dtype=float), h.wall_top.to_numpy(dtype=float)
    watch = list(res.wall_watch or [math.nan] * 4)   # a copy: the probe's memo keeps its raw readings
    for k, name in ((0, "wall"), (2, "wall_top")):
        if cfg.gauge_zero == "still" and math.isfinite(rest[name]):
            watch[k] -= rest[name]
    at_out = int(np.nanargmax(wall)) if np.isfinite(wall).any() else None
    if at_out is not None and not wall[at_out] < watch[0]:   # an output read it (also: no watch)
        watch[0], watch[1] = float(wall[at_out]), float(h.t_clock.iloc[at_out])
    metrics = {"wall_runup_max": watch[0] if at_out is not None else math.nan,
               "wall_runup_time": watch[1] if at_out is not None else math.nan,
               # the highest fluid at the face, drops that left the sheet too (session 9 and before read this)
               "wall_top_max": float(np.nanmax(np.append(top, watch[2]))) if np.isfinite(top).any() else math.nan,
               # the maximum as the outputs alone read it (the lab's 0.05 s interval by default)
               "wall_runup_max_at_outputs": float(np.nanmax(wall)) if np.isfinite(wall).any() else math.nan,
               "H_over_d": st.H_over_d,
               "max_speed": float(h.max_speed.max()),
               "c0_over_max_speed": cfg.c_factor * spec.speed / max(float(h.max_speed.max()), 1e-12)}
    for name in names:
        metrics[f"gauge_peak_{name}"] = fl.peak(h.t_clock, h[name])[0]
        # the settled still water's reading above the nominal level, subtracted (zero_gauges)
        metrics[f"gauge_rest_{name}"] = rest[name]
    metrics["wall_rest"] = rest["wall"]
    if spec.beach is not None:  # the water's edge on a beach before the wall (NaN wall run-up if dry)
        metrics["beach_runup_max"] = float(np.nanmax(h.runup))
    series = {"gauges.csv": gauges, "history.csv": h}
    if res.best is not None:   # the water against the wall at the output of the highest run-up
        film, thin = wall_film(res, cfg)
        series["wall_film.csv"] = film
        metrics["wall_sheet_top_thickness_over_dx"] = thin
        if thin < fl.FILM_RESOLVED:
            print(f"{NAME}: warning: at the highest run-up (t = {res.best[0] + spec.t_clock:.3f} s) the sheet's top "
                  f"{fl.FILM_TOP:g} dx at the wall is {thin:.2g} dx thick, under {fl.FILM_RESOLVED:g}: a column of particles "
                  f"there stretches by opening gaps: the sheet's run-up (wall_runup_max) ends at such a gap, which the spacing does not "
                  f"resolve; read it beside wall_top_max, the highest fluid at the face (wall_film.csv has the "
                  f"water against the wall by height)", file=sys.stderr)
    if spec.crest is not None:   # a user's sea wall: what passed its crest, and the discharge over it
        over = overtopping(h)
        series["overtopping.csv"] = over
        metrics.update(overtopped_volume=float(over.overtopped_volume.iloc[-1]),
                       landed_volume=float(over.landed_volume.iloc[-1]),
                       overtopping_discharge_max=float(over.discharge.max()),
                       crest_runup_max=float(np.nanmax(h.crest_top)) if h.crest_top.notna().any() else math.nan,
                       crest_x=spec.crest[0], crest_z=float(np.interp(spec.crest[0], spec.bed[:, 0], spec.bed[:, 1])))
    lab = nswe = sgn = None
    if st.lab and cfg.lab_wave():
        more, lab = lab_comparison(cfg.case, h, metrics["wall_runup_max"])
        metrics.update(more)
        if cfg.nswe_dx > 0 and not cfg.bathymetry:
            more, nswe = nswe_comparison(cfg, spec.t_clock + st.t_end)
            metrics.update(more)
            if nswe is not None:
                series["nswe_gauges.csv"] = nswe
        if cfg.sgn_dx > 0 and not cfg.bathymetry:
            more, sgn = sgn_comparison(cfg, spec.t_clock + st.t_end)
            metrics.update(more)
            if sgn is not None:
                series["sgn_gauges.csv"] = sgn
    m = res.sim.pa.m[res.sim.pa.fluid]
    metrics["mass_drift"] = abs(res.sim.fluid_mass() - float(np.sum(m))) / float(np.sum(m))
    result = CaseResult(NAME, res.outcome.status,
                        config_params(cfg, h=cfg.h, c0=cfg.c_factor * spec.speed, t_start=spec.t_clock,
                                      t_stop=spec.t_clock + st.t_end, gauges_x=dict(spec.gauges)),
                        res.sim.pa.n, res.outcome.n_steps, res.outcome.wall_time_s, metrics,
                        series, res.outcome.reason,
                        extra={"max_runup_state": res.best, "lab": lab, "nswe": nswe, "sgn": sgn}, compile_s=res.outcome.compile_s)
    if out_dir is not None:
        result.write(out_dir)
    return result


def wall_film(res: "fl.FlumeRun", cfg: Config) -> tuple[pd.DataFrame, float]:
    """The water against the end wall by height (cases/_flume.wall_film) in the state of the output that
    read the highest run-up, up to the highest fluid there, and the sheet's top FILM_TOP dx's thickness
    over dx (cases/_flume.film_top_thickness; under FILM_RESOLVED: one stretching column)."""
    pa, sc = res.best[1], res.scene
    fluid = pa.kind == fl.FLUID
    x, vol = pa.x[fluid], pa.m[fluid] / pa.rho[fluid]
    sheet, top = fl.wall_reading(x, sc, cfg)
    film = fl.wall_film(x, vol, sc.spec.wall_x, sc.spec.level, cfg.dx, top)
    return film, fl.film_top_thickness(film, sheet, cfg.dx) / cfg.dx


# ---------------------------------------------------------------------------- report
def plot(result: CaseResult):
    """SPH gauges over the lab records (G5..G10 and the wall), and the scene at the highest run-up."""
    import matplotlib.pyplot as plt

    g = result.series["gauges.csv"]
    lab = result.extra.get("lab")
    nswe = result.extra.get("nswe")
    sgn = result.extra.get("sgn")
    if sgn is None and "sgn_gauges.csv" in result.series:
        sgn = result.series["sgn_gauges.csv"]
    cols = [c for c in g.columns if c not in ("t", "G4A", "G4B", "G4C")]
    over = result.series.get("overtopping.csv")
    n = len(cols) + (over is not None)
    fig, axes = plt.subplots(n, 1, figsize=(9, 1.5 * n), sharex=True)
    if over is not None:   # a user's sea wall: the volume over its crest
        ax = np.atleast_1d(axes)[-1]
        ax.plot(over.t, over.overtopped_volume, "b-", lw=1, label="passed the crest")
        ax.plot(over.t, over.landed_volume, "b:", lw=1, label="behind the crest now")
        ax.set_ylabel("overtopped [m^2]", fontsize=8)
        ax.legend(fontsize=7)
    for ax, c in zip(np.atleast_1d(axes), cols):
        ax.plot(g.t, g[c], "b-", lw=1, label="SPH")
        if lab is not None and c in lab:
            ax.plot(lab.t, lab[c], "k-", lw=0.7, alpha=0.7, label="lab (CHL 1995)")
            level = result.metrics.get(f"gauge_lab_clipped_{c}")
            if level is not None and math.isfinite(level):
                ax.axhline(level, color="r", ls=":", lw=0.8)
                ax.annotate(f"lab gauge clipped at {level:.4f} m: its crest a lower bound", (0.01, 0.85),
                            xycoords="axes fraction", fontsize=7, color="r")
        if nswe is not None and c in nswe:
            ax.plot(nswe.t, nswe[c], "g--", lw=0.8, label="shallow water (from the lab's G4)")
        if sgn is not None and c in sgn:
            ax.plot(sgn.t, sgn[c], "m-.", lw=0.8, label="Serre-Green-Naghdi (from G4, to breaking)")
        if c == "wall" and "wall_runup_lab" in result.metrics:
            ax.axhline(result.metrics["wall_runup_lab"], color="k", ls=":", lw=0.8, label="lab max run-up")
        ax.set_ylabel(f"{c} [m]", fontsize=8)
    np.atleast_1d(axes)[0].legend(fontsize=7)
    np.atleast_1d(axes)[-1].set_xlabel("t [s] (paddle file's clock)")
    # the run's span, not the lab record's
    np.atleast_1d(axes)[-1].set_xlim(float(g.t.iloc[0]), float(g.t.iloc[-1]))
    fig.tight_layout()
    return fl.with_picture(fig, result)


MEDIA = True
SWEEP = dict(metric="runup_rel_error", dx=(0.05, 0.04, 0.03), quick_dx=(0.05, 0.04), order=None,
             variants={"lab paddle file": {}, "piston sending the lab's G4 record": {"wave_maker": "record"}})


if __name__ == "__main__":
    raise SystemExit(main(__name__))
