"""Speed against accuracy (`make bench`): methods, reference, work-precision, stability."""
