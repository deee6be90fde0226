// Fixture of the dbc_literals self-test: the speed limit retyped by hand must be found.
double clamp_speed(double v) { return v > 40.95 ? 40.95 : v; }
