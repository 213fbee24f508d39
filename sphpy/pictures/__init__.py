"""The pictures (matplotlib, through its object API on an Agg canvas).

    plot            `sphpy plot`: a TSV file's frame against the exact solution
    figures         `sphpy figures`: builds every figure below into one folder
    report          the seed report's Figures 1-9
    work_precision  the work-precision chart;  front: the front drawn from any sweep table
    stability       the stability maps and the atlas;  sweep_figures: the front's and atlas's sweeps
    kernels         the kernel study and the pairing figure
    scenes          the scenes' gallery, the sound wave's order, the switches
    style           the line styles and the frame every figure shares
"""
