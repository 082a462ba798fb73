// Tabor verification — thin RAII wrapper around CVODE (SUNDIALS 6) for the single-contact ODEs.
// Private to verification/src.
#pragma once

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace tabor::verification::detail {

class CvodeRunner {
public:
    using Rhs = std::function<void(double t, const double* y, double* ydot)>;
    using Roots = std::function<void(double t, const double* y, double* g)>;

    CvodeRunner(int n, int nroots, double rtol, std::vector<double> atol) : n_(n), nroots_(nroots), rtol_(rtol) {
        check(SUNContext_Create(nullptr, &ctx_), "SUNContext_Create");
        y_ = N_VNew_Serial(n, ctx_);
        abstol_ = N_VNew_Serial(n, ctx_);
        for (int k = 0; k < n; ++k) NV_Ith_S(abstol_, k) = atol[k];
        mem_ = CVodeCreate(CV_ADAMS, ctx_);
        if (!mem_) throw std::runtime_error("CVodeCreate failed");
        A_ = SUNDenseMatrix(n, n, ctx_);
        LS_ = SUNLinSol_Dense(y_, A_, ctx_);
        dirs_.assign(nroots, 0);
    }
    ~CvodeRunner() {
        if (mem_) CVodeFree(&mem_);
        if (LS_) SUNLinSolFree(LS_);
        if (A_) SUNMatDestroy(A_);
        if (abstol_) N_VDestroy(abstol_);
        if (y_) N_VDestroy(y_);
        if (ctx_) SUNContext_Free(&ctx_);
    }
    CvodeRunner(const CvodeRunner&) = delete;
    CvodeRunner& operator=(const CvodeRunner&) = delete;

    Rhs rhs;
    Roots roots;
    void set_directions(std::vector<int> d) { dirs_ = std::move(d); }

    /// (Re)start at (t0, y0): first call CVodeInit, later CVodeReInit (after a mode switch).
    void start(double t0, const double* y0, double h0 = 0.0) {
        for (int k = 0; k < n_; ++k) NV_Ith_S(y_, k) = y0[k];
        if (!initialised_) {
            check(CVodeInit(mem_, &CvodeRunner::f, t0, y_), "CVodeInit");
            check(CVodeSetUserData(mem_, this), "CVodeSetUserData");
            check(CVodeSVtolerances(mem_, rtol_, abstol_), "CVodeSVtolerances");
            check(CVodeSetLinearSolver(mem_, LS_, A_), "CVodeSetLinearSolver");
            check(CVodeSetMaxNumSteps(mem_, 2000000), "CVodeSetMaxNumSteps");
            check(CVodeSetMaxErrTestFails(mem_, 50), "CVodeSetMaxErrTestFails");
            check(CVodeSetMaxConvFails(mem_, 50), "CVodeSetMaxConvFails");
            check(CVodeSetErrHandlerFn(mem_, &CvodeRunner::silent, nullptr), "CVodeSetErrHandlerFn");
            if (nroots_ > 0) check(CVodeRootInit(mem_, nroots_, &CvodeRunner::g), "CVodeRootInit");
            initialised_ = true;
        } else {
            check(CVodeReInit(mem_, t0, y_), "CVodeReInit");
        }
        if (nroots_ > 0) check(CVodeSetRootDirection(mem_, dirs_.data()), "CVodeSetRootDirection");
        check(CVodeSetInitStep(mem_, h0), "CVodeSetInitStep");
        check(CVodeSetStopTime(mem_, 1e300), "CVodeSetStopTime");
    }

    /// One internal step toward tmax (CV_ONE_STEP, stop time tmax). Returns true at a root
    /// (`found` then holds CVodeGetRootInfo), false otherwise; t, y receive the new point.
    bool step(double tmax, double& t, double* y, std::vector<int>& found) {
        check(CVodeSetStopTime(mem_, tmax), "CVodeSetStopTime");
        const int flag = CVode(mem_, tmax, y_, &t, CV_ONE_STEP);
        if (flag < 0) throw std::runtime_error("CVode failed with flag " + std::to_string(flag) + " at t = " + std::to_string(t));
        for (int k = 0; k < n_; ++k) y[k] = NV_Ith_S(y_, k);
        ++steps;
        if (flag == CV_ROOT_RETURN) {
            found.assign(nroots_, 0);
            check(CVodeGetRootInfo(mem_, found.data()), "CVodeGetRootInfo");
            return true;
        }
        return false;
    }
    /// Dense output y(t) within the last step.
    void dense(double t, double* y) {
        N_Vector tmp = N_VNew_Serial(n_, ctx_);
        check(CVodeGetDky(mem_, t, 0, tmp), "CVodeGetDky");
        for (int k = 0; k < n_; ++k) y[k] = NV_Ith_S(tmp, k);
        N_VDestroy(tmp);
    }
    long steps = 0;

private:
    static int f(sunrealtype t, N_Vector y, N_Vector yd, void* ud) {
        auto* self = static_cast<CvodeRunner*>(ud);
        self->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yd));
        return 0;
    }
    static int g(sunrealtype t, N_Vector y, sunrealtype* gout, void* ud) {
        auto* self = static_cast<CvodeRunner*>(ud);
        self->roots(t, N_VGetArrayPointer(y), gout);
        return 0;
    }
    static void silent(int, const char*, const char*, char*, void*) {}
    static void check(int flag, const char* what) {
        if (flag < 0) throw std::runtime_error(std::string(what) + " failed with flag " + std::to_string(flag));
    }
    int n_, nroots_;
    double rtol_;
    bool initialised_ = false;
    SUNContext ctx_ = nullptr;
    N_Vector y_ = nullptr, abstol_ = nullptr;
    void* mem_ = nullptr;
    SUNMatrix A_ = nullptr;
    SUNLinearSolver LS_ = nullptr;
    std::vector<int> dirs_;
};

}  // namespace tabor::verification::detail
