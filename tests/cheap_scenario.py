"""The cheapest scenario that still has a GPS outage window: the tests that run the whole chain start from it."""

CHEAP = "name: cheap\nmission: {preset: ci_low_altitude}\ntimeline: [{type: gps_outage, t0_s: 40.0, t1_s: 60.0}]\n"
