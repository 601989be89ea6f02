//! Side files a job names: read here, parsed into plain data for the stages.
