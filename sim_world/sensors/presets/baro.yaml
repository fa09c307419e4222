# Barometer presets: preset name -> BaroConfig parameters (1-sigma; 1 m is about 12 Pa near sea level).
ms5611:
  # TE MS5611-01BA (the usual MAV barometer): resolution 0.012 mbar = 1.2 Pa RMS at OSR 4096; in a
  # vented enclosure on a flying MAV the propwash and airflow make it about 0.3 m (3.6 Pa) of white noise,
  # and the weather plus self-heating drift a few metres over minutes.
  rate_hz: 7.0            # the paper's barometer rate (Sec. 5.1)
  latency_s: 0.0
  white_sigma_pa: 3.6     # ~0.3 m
  drift_sigma_pa: 12.0    # ~1 m
  drift_tau_s: 300.0
  temperature_sigma_k: 0.1
