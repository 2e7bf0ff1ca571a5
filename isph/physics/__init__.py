"""Terms of the prediction step (eq 6), one module each; they never call each other."""
