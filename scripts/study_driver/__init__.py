"""The study driver behind scripts/slump_study.py, one idea a module:

    prm          reading and writing deal.II parameter files, includes
    study_file   the study file's entries, checked
    executable   the solver: path, identity, capabilities
    cases        the grid, derived entries, each case's input and fingerprint
    case_record  what a case directory holds; when a result is reused
    launch       a case's command line and task spec
    case_task    the task that runs a case on a Dask worker
    engine       Dask: the local cluster or a scheduler, submission, stop
    bisection    parallel bisection of a threshold
    validation   --validate of every case before any runs
    lock         one invocation of a study at a time
    progress     done / running / queued and the time left
    outputs      results.csv, thresholds.csv, study.json, figures
    runner       one invocation: the steps above in order
    cli          the command line
"""
