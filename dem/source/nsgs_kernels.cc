#include <slump/dem/nsgs_kernels.h>

#include <cstdlib>
#include <stdexcept>

namespace slump::dem
{
  namespace
  {
    // What the processor runs (the kernels this build has are known at
    // compile time: SLUMP_DEM_AVX2_KERNEL, SLUMP_DEM_AVX512_KERNEL).
    bool processor_has(const Kernel k)
    {
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
      __builtin_cpu_init();
      if (k == Kernel::avx512)
        return __builtin_cpu_supports("avx512f");
      if (k == Kernel::avx2)
        return __builtin_cpu_supports("avx2");
#endif
      return k == Kernel::scalar || k == Kernel::automatic;
    }

    bool built_with(const Kernel k)
    {
      switch (k)
      {
        case Kernel::avx512:
#if defined(SLUMP_DEM_AVX512_KERNEL)
          return true;
#else
          return false;
#endif
        case Kernel::avx2:
#if defined(SLUMP_DEM_AVX2_KERNEL)
          return true;
#else
          return false;
#endif
        default:
          return true;
      }
    }
  } // namespace

  std::string kernel_name(const Kernel k)
  {
    switch (k)
    {
      case Kernel::automatic:
        return "auto";
      case Kernel::avx512:
        return "avx512";
      case Kernel::avx2:
        return "avx2";
      case Kernel::scalar:
        return "scalar";
    }
    return "?";
  }

  Kernel kernel_from_name(const std::string &name)
  {
    for (const Kernel k :
         {Kernel::automatic, Kernel::avx512, Kernel::avx2, Kernel::scalar})
      if (name == kernel_name(k))
        return k;
    throw std::invalid_argument("Solver/Kernel = " + name
                                + ": must be auto, avx512, avx2 or scalar");
  }

  bool kernel_available(const Kernel k)
  {
    static const bool avx512
      = built_with(Kernel::avx512) && processor_has(Kernel::avx512);
    static const bool avx2
      = built_with(Kernel::avx2) && processor_has(Kernel::avx2);
    return k == Kernel::avx512 ? avx512 : k == Kernel::avx2 ? avx2 : true;
  }

  std::vector<Kernel> available_kernels()
  {
    std::vector<Kernel> list;
    for (const Kernel k : {Kernel::avx512, Kernel::avx2, Kernel::scalar})
      if (kernel_available(k))
        list.push_back(k);
    return list;
  }

  std::vector<Kernel> built_kernels()
  {
    std::vector<Kernel> list;
    for (const Kernel k : {Kernel::avx512, Kernel::avx2, Kernel::scalar})
      if (built_with(k))
        list.push_back(k);
    return list;
  }

  Kernel resolve_kernel(const Kernel requested)
  {
    std::string entry = "Solver/Kernel";
    Kernel      k     = requested;
    if (k == Kernel::automatic)
    {
      const char *env = std::getenv("SLUMP_DEM_KERNEL");
      if (env == nullptr || env[0] == '\0')
        return available_kernels().front();
      entry = "environment variable SLUMP_DEM_KERNEL";
      try
      {
        k = kernel_from_name(env);
      }
      catch (const std::invalid_argument &)
      {
        throw std::invalid_argument(entry + " = " + env
                                    + ": must be auto, avx512, avx2 or "
                                      "scalar");
      }
      if (k == Kernel::automatic)
        return available_kernels().front();
    }
    if (kernel_available(k))
      return k;
    std::string here;
    for (const Kernel a : available_kernels())
      here += (here.empty() ? "" : ", ") + kernel_name(a);
    throw std::invalid_argument(entry + " = " + kernel_name(k) + ": "
                                + (built_with(k)
                                     ? "this processor cannot run it"
                                     : "this build does not have it")
                                + " (available here: " + here + ")");
  }

  SweepFunction
  sweep_function(const Kernel k, const bool check, const bool relax)
  {
    switch (k)
    {
#if defined(SLUMP_DEM_AVX512_KERNEL)
      case Kernel::avx512:
        return avx512_sweep(check, relax);
#endif
#if defined(SLUMP_DEM_AVX2_KERNEL)
      case Kernel::avx2:
        return avx2_sweep(check, relax);
#endif
      case Kernel::scalar:
        return scalar_sweep(check, relax);
      default:
        throw std::logic_error("sweep_function: kernel " + kernel_name(k)
                               + " is not a resolved kernel of this build");
    }
  }
} // namespace slump::dem
