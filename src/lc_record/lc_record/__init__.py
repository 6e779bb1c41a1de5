"""What a run leaves: the rosbag2/MCAP bag and its recorder node, the series read back from it, summary.json with
the metrics and the lane-change records, report.png, and the message-by-message comparison of two streams.

    bag          MCAP writer and reader, message definitions, salvage
    recorder     the lc_recorder node
    summary      series, metrics, expectations, summary.json
    lanechanges  the per-lane-change records
    report       report.png (report_lc: its lane-change rows)
    results      summary.json + report.png + the headline, for every launcher
    compare      two message streams compared field by field (replay --through)
"""
