// SPDX-License-Identifier: MIT
#pragma once
/// \file Prepare.h
/// A settled bed made ready for the release under another protocol (the calibration study): the paper does not say
/// how its bed came to carry only half its weight on the base (W* = 5.19 N of 9.87 N), and these are the steps that
/// could make the grains slide down the walls and so mobilise the walls' friction (Janssen's assumption). From a
/// fill's restart file:
///  1. applyContactLaw: the contact law is set from the options (defaults: the paper's; so a bed settled at another
///     restitution or friction gets the literal law back), with the walls' own friction if asked;
///  2. lowerBase: the base is lowered by baseDrop at dropSpeed, and stays there (the base plane is then at z = -D);
///  3. tapBase: n taps of the base, each one sine period of amplitude tapAmplitude and frequency tapFrequency followed
///     by a pause of tapPause;
///  4. the bed settles again (the fill's criterion). All five walls stay fixed; release frees the movable one
///     afterwards.
/// The stage and the protocol's parameters are kept in the restart file: a resumed run continues with the protocol it
/// was started with.
#include "Settling.h"

#include <string>

namespace dpm::scene {

struct PrepareParameters : SceneParameters {
    double baseDrop = 0, dropSpeed = 5e-3;                          ///< [m], [m/s]
    unsigned taps = 0;
    double tapAmplitude = 1e-4, tapFrequency = 50, tapPause = 0.05; ///< [m], [Hz], [s]
};

class Prepare : public Mercury3D {
public:
    PrepareParameters p;
    SettlingCheck settling;
    bool resumed = false;

    /// Stages of the protocol, in order.
    enum class Stage : int { DROP = 0, TAP = 1, SETTLE = 2, DONE = 3 };

    void actionsOnRestart() override;
    /// The grains' species gets the options' contact law; the walls get their own friction if asked.
    void applyContactLaw();
    /// The base's velocity for this step: the stage's motion, or at rest.
    void actionsBeforeTimeStep() override;
    void actionsAfterTimeStep() override {
        if (stage_ == Stage::SETTLE && settling.check(*this)) stage_ = Stage::DONE;
    }
    bool continueSolve() const override { return stage_ != Stage::DONE; }
    bool isDone() const { return stage_ == Stage::DONE; }
    void printTime() const override;

protected:
    std::string writeUserRestartData() const override;
    void readUserRestartData(const std::string& line) override;

private:
    /// Stage 2 at time t of the stage: down at dropSpeed, the last step landing exactly at -baseDrop.
    void lowerBase(BaseWall* base, double t);
    /// Stage 3 at time t of the stage: the sine of the current tap, or its pause, at the position the step ends at.
    void tapBase(BaseWall* base, double t);
    void nextStage(Stage s);
    Stage stage_ = Stage::SETTLE;
    double stageStart_ = 0;
};

} // namespace dpm::scene
