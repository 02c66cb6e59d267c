# Times R fastICA (parallel, logcosh) on a raw little-endian float64 N x P matrix (row-major).
# Usage: Rscript fastica_peer.R INPUT N P METHOD TOL MAXIT REPEATS OUTPUT
#   METHOD  "C" (the package's C code) or "R" (its R code)
# Prints seconds=<best of REPEATS, wall clock> iterations=<iterations of one verbose run> and
# writes the unmixing matrix (P x P, s = W (x - mean), row-major float64) to OUTPUT.
suppressPackageStartupMessages(library(fastICA))

args <- commandArgs(trailingOnly = TRUE)
input <- args[1]
n <- as.integer(args[2])
p <- as.integer(args[3])
method <- args[4]
tol <- as.numeric(args[5])
maxit <- as.integer(args[6])
repeats <- as.integer(args[7])
output <- args[8]

x <- matrix(readBin(input, "double", n * p, size = 8, endian = "little"), nrow = n, ncol = p,
            byrow = TRUE)

fit <- function(verbose = FALSE) {
  set.seed(0)
  fastICA(x, n.comp = p, alg.typ = "parallel", fun = "logcosh", alpha = 1, method = method,
          row.norm = FALSE, maxit = maxit, tol = tol, verbose = verbose)
}

best <- Inf
for (i in seq_len(repeats)) {
  start <- proc.time()[["elapsed"]]
  result <- fit()
  best <- min(best, proc.time()[["elapsed"]] - start)
}

# When verbose, fastICA reports one "Iteration i tol = ..." line per iteration: on the output
# (method "C") or as a message (method "R").
messages <- character()
printed <- capture.output(withCallingHandlers(fit(verbose = TRUE), message = function(m) {
  messages <<- c(messages, conditionMessage(m))
  invokeRestart("muffleMessage")
}))
iterations <- sum(grepl("^Iteration", c(printed, messages)))

# S = X_centred K W, so for one sample as a column: s = t(K W) (x - mean).
unmixing <- t(result$K %*% result$W)
writeBin(as.vector(t(unmixing)), output, size = 8, endian = "little")
cat(sprintf("seconds=%.6f iterations=%d\n", best, iterations))
