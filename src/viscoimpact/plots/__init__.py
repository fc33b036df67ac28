"""Figures drawn from the computed results, one module per figure family (Agg, PNG + PDF)."""
