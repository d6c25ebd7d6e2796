# Fig. 7 / claim R3: the baseline free-free aircraft (wing 3 ft aft of the CG, tail), no blowing.
study: fig07_aircraft_no_blowing
description: baseline free-free aircraft, no blowing
base: ../configs/baseline.yaml
