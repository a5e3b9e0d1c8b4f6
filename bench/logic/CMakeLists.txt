dvr_bench(dvr_logic_bench SOURCES logic_bench.cc DEPS dvr_logic dvr_domains)
