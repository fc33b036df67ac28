"""Figures and tables of the paper, one module each, as xarray Datasets and DataFrames."""
