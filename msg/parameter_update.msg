# Published whenever parameters change; modules re-read theirs.
uint64 timestamp            # [us]
uint32 instance             # increments with every change
